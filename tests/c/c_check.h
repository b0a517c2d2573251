/* Checks for the C interface's tests (plain C99): a failed check prints the
 * condition and vismo's last error message and makes main return 1. */
#ifndef VISMO_TESTS_C_CHECK_H
#define VISMO_TESTS_C_CHECK_H

#include <stdio.h>
#include <string.h>

#include "vismo/vismo.h"

#define CHECK(condition)                                                                            \
  do {                                                                                              \
    if (!(condition)) {                                                                             \
      fprintf(stderr, "%s:%d: CHECK(%s) failed (last error: %s)\n", __FILE__, __LINE__, #condition, \
              vismo_last_error());                                                                  \
      return 1;                                                                                     \
    }                                                                                               \
  } while (0)

#define CHECK_OK(call) CHECK((call) == VISMO_OK)

/* Whether vismo_last_error() contains `text`. */
static inline int last_error_mentions(const char* text) { return strstr(vismo_last_error(), text) != NULL; }

#endif
