# Builds the Fortran demo against an installed vismo with pkg-config:
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig   (then: mpirun -np 4 ./fortran_demo)
SRC_DIR ?= .
FC = mpifort
FFLAGS ?= -O2 -std=f2008 -Wall -Wextra -ffpe-trap=invalid,zero,overflow
EXTRA_FLAGS ?=
VISMO_FFLAGS := $(shell pkg-config --cflags vismo-fortran)
VISMO_LIBS := $(shell pkg-config --libs vismo-fortran) -Wl,-rpath,$(shell pkg-config --variable=libdir vismo)

fortran_demo: halo_exchange.o field_dump.o fortran_demo.o
	$(FC) $(FFLAGS) $(EXTRA_FLAGS) $^ -o $@ $(VISMO_LIBS)

fortran_demo.o: $(SRC_DIR)/fortran_demo.f90 halo_exchange.o field_dump.o
	$(FC) $(FFLAGS) $(EXTRA_FLAGS) $(VISMO_FFLAGS) -c $< -o $@

field_dump.o: $(SRC_DIR)/field_dump.f90
	$(FC) $(FFLAGS) $(EXTRA_FLAGS) -c $< -o $@

halo_exchange.o: $(SRC_DIR)/halo_exchange.f90
	$(FC) $(FFLAGS) $(EXTRA_FLAGS) -c $< -o $@

clean:
	rm -f fortran_demo *.o *.mod

.PHONY: clean
