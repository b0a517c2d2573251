/* Small fields for the C interface's tests: arrays laid out as a simulation
 * holds them (x fastest, ghost layers around the owned nodes). */
#ifndef VISMO_TESTS_C_FIELDS_H
#define VISMO_TESTS_C_FIELDS_H

#include <math.h>
#include <stdint.h>

#include "vismo/vismo.h"

/* A block of `allocated` nodes with the given ghosts, the first owned node
 * at `origin`, spacing 1 along every axis. */
static inline vismo_block test_block(const void* data, vismo_type type, const int64_t allocated[3],
                                     const int32_t ghost_low[3], const int32_t ghost_high[3],
                                     const double origin[3]) {
  vismo_block b;
  int axis;
  b.data = data;
  b.type = type;
  b.element_count = allocated[0] * allocated[1] * allocated[2];
  for (axis = 0; axis < 3; ++axis) {
    b.allocated[axis] = allocated[axis];
    b.ghost_low[axis] = ghost_low[axis];
    b.ghost_high[axis] = ghost_high[axis];
    b.origin[axis] = origin[axis];
    b.spacing[axis] = 1.0;
  }
  return b;
}

/* Distance of each node's world position from `centre` (ghosts included),
 * as doubles, into `values` (allocated[0] x allocated[1] x allocated[2]). */
static inline void fill_distance(double* values, const int64_t allocated[3], const int32_t ghost_low[3],
                                 const double origin[3], const double centre[3]) {
  int64_t i, j, k;
  for (k = 0; k < allocated[2]; ++k)
    for (j = 0; j < allocated[1]; ++j)
      for (i = 0; i < allocated[0]; ++i) {
        const double x = origin[0] + (double)(i - ghost_low[0]) - centre[0];
        const double y = origin[1] + (double)(j - ghost_low[1]) - centre[1];
        const double z = origin[2] + (double)(k - ghost_low[2]) - centre[2];
        values[i + allocated[0] * (j + allocated[1] * k)] = sqrt(x * x + y * y + z * z);
      }
}

#endif
