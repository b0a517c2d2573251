# Builds the C and Fortran consumers against an installed vismo with pkg-config, as a Makefile user
# would: make -f PATH/Makefile SRC_DIR=PATH (PKG_CONFIG_PATH naming the prefix's lib/pkgconfig).
SRC_DIR ?= .
CC ?= cc
FC = gfortran
EXTRA_FLAGS ?=
VISMO_LIBDIR := $(shell pkg-config --variable=libdir vismo)
RPATH := -Wl,-rpath,$(VISMO_LIBDIR)

all: c_consumer fortran_consumer

c_consumer: $(SRC_DIR)/consumer.c
	$(CC) -std=c99 -Wall -Wextra -Werror $(EXTRA_FLAGS) $$(pkg-config --cflags vismo) $< -o $@ \
	  $$(pkg-config --libs vismo) $(RPATH) -lm

fortran_consumer: $(SRC_DIR)/../consumer_fortran/consumer.f90
	$(FC) -std=f2008 -Wall -Wextra -Werror $(EXTRA_FLAGS) $$(pkg-config --cflags vismo-fortran) $< -o $@ \
	  $$(pkg-config --libs vismo-fortran) $(RPATH)

.PHONY: all
