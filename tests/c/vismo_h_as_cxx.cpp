// vismo.h compiles as C++ on its own (no vismo C++ header behind it): this
// file is built, warning-free, as part of the C interface's tests.
#include "vismo/vismo.h"

static_assert(VISMO_OK == 0, "VISMO_OK is 0 in C and C++");
static_assert(sizeof(vismo_block) > 0, "vismo_block is a complete type");
// The Fortran module declares vismo_block_placement member for member
// (bind(c)): three int64 offsets, three int64 counts, three int32 flags and
// the int of the enumeration, without padding.
static_assert(sizeof(vismo_block_placement) == 64, "vismo_block_placement has the layout vismo.f90 declares");
