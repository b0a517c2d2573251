# vismo's public headers: what a user includes, and all that the install step
# may put under include/ (tests/headers and tests/install check both). Paths
# are relative to an include root. Everything else is internal: it lives in
# src/include/vismo/detail, in namespace vismo::detail, and is never installed
# (docs/architecture.md, "Public surface").
set(VISMO_PUBLIC_HEADERS
  vismo/vismo.hpp
  vismo/camera.hpp
  vismo/color.hpp
  vismo/colormap.hpp
  vismo/communicator.hpp
  vismo/composite.hpp
  vismo/error.hpp
  vismo/field.hpp
  vismo/field_set.hpp
  vismo/grid_placement.hpp
  vismo/image.hpp
  vismo/image_io.hpp
  vismo/pixel_rect.hpp
  vismo/render.hpp
  vismo/renderer.hpp
  vismo/scene.hpp
  vismo/statistics.hpp
  vismo/stats.hpp
  vismo/transfer_function.hpp
  vismo/vec3.hpp
  vismo/version.hpp
  vismo/walk_counters.hpp
  # The one installed internal: the allocator of Image's buffers and of
  # Communicator's ByteBuffer, templates whose type is part of those classes.
  vismo/detail/block_cache.hpp)
# The C interface (component c), the MPI transport (component mpi), and the
# C interface's MPI entry points (both).
set(VISMO_PUBLIC_HEADERS_C vismo/vismo.h)
set(VISMO_PUBLIC_HEADERS_MPI vismo/mpi/communicator.hpp)
set(VISMO_PUBLIC_HEADERS_C_MPI vismo/mpi/vismo_mpi.h)
# The Fortran module (component fortran) is installed next to them.
set(VISMO_PUBLIC_FORTRAN_MODULES vismo/fortran/vismo.mod)
