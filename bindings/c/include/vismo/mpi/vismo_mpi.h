/* The vismo C interface's entry points that take an MPI_Comm: the one C
 * header of vismo that includes mpi.h (vismo/vismo.h takes the Fortran
 * handle, an integer, and so needs no MPI). */
#ifndef VISMO_MPI_VISMO_MPI_H
#define VISMO_MPI_VISMO_MPI_H

#include <mpi.h>

#include "vismo/vismo.h"

#ifdef __cplusplus
extern "C" {
#endif

/** As vismo_create_from_file_fortran_comm, with a C communicator. */
vismo_status vismo_create_from_file_comm(MPI_Comm comm, const char* path, vismo_renderer** renderer);
/** As vismo_create_from_text_fortran_comm, with a C communicator. */
vismo_status vismo_create_from_text_comm(MPI_Comm comm, const char* yaml, vismo_renderer** renderer);

#ifdef __cplusplus
}
#endif

#endif /* VISMO_MPI_VISMO_MPI_H */
