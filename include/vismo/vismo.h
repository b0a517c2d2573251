/* The C interface of vismo: a simulation written in C (or any language that
 * calls C, such as Fortran through ISO_C_BINDING) renders in situ through an
 * opaque renderer made from a YAML configuration (docs/config.md). C99; the
 * same header compiles as C++ and needs none of vismo's C++ headers.
 *
 * Every call returns a vismo_status; VISMO_OK is 0. On any other status
 * vismo_last_error() gives the message of this thread's last failed call.
 * No C++ exception ever leaves a call. Collective calls (create, publish,
 * close, destroy with a communicator) fail on every rank when they fail on
 * one. See docs/c_api.md. */
#ifndef VISMO_VISMO_H
#define VISMO_VISMO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** What a call did: 0 when it succeeded. */
typedef enum vismo_status {
  VISMO_OK = 0,
  /** A null pointer, a bad size, extent, ghost width, origin or spacing;
   *  the message names the field. */
  VISMO_ERROR_INVALID_ARGUMENT = 1,
  /** The configuration does not parse or breaks a rule; the message is
   *  "file:line:column: key.path: what". */
  VISMO_ERROR_CONFIG = 2,
  /** A file could not be read or an image could not be written. */
  VISMO_ERROR_IO = 3,
  /** Any other failure inside vismo (an MPI error, out of memory, a
   *  call made while another runs on the same renderer). */
  VISMO_ERROR_RUNTIME = 4
} vismo_status;

/** The element type of a block. */
typedef enum vismo_type { VISMO_FLOAT32 = 1, VISMO_FLOAT64 = 2 } vismo_type;

/** A renderer: made by vismo_create*, freed by vismo_destroy. */
typedef struct vismo_renderer vismo_renderer;

/** One block of a field as the simulation allocated it. Arrays are x
 *  fastest (C's a[z][y][x], Fortran's a(x, y, z)), contiguous.
 *  `allocated` counts every node of the array along x, y, z, ghosts
 *  included; `ghost_low` and `ghost_high` count the ghost layers before the
 *  first and after the last owned node of each axis; `element_count` is the
 *  number of elements the array holds, checked against the extents.
 *  `origin` is the world position of the first owned node, `spacing` the
 *  distance between nodes. */
typedef struct vismo_block {
  const void* data;
  vismo_type type;
  int64_t element_count;
  int64_t allocated[3];
  int32_t ghost_low[3];
  int32_t ghost_high[3];
  double origin[3];
  double spacing[3];
} vismo_block;

/** Who renders the nodes two neighbouring blocks both hold
 *  (docs/compositing.md). 0 is neither, so a placement left zeroed is
 *  refused rather than read as one of them. */
typedef enum vismo_ownership {
  /** Every global node is owned by exactly one block, which keeps ghost
   *  layers copied from its neighbours (finite differences): a block
   *  renders the cell from its last owned node to the next block's first
   *  from its first high ghost layer, so it needs one on each axis with a
   *  neighbour above (or a periodic wrap). */
  VISMO_OWNERSHIP_DISJOINT = 1,
  /** Neighbours share the nodes of their common face. */
  VISMO_OWNERSHIP_SHARED_FACES = 2
} vismo_ownership;

/** Where a block's owned nodes sit in the global grid. `global_offset` is
 *  the global index (0-based) of the first owned node along x, y, z,
 *  `global_dims` the global node count (the wrap copy of a periodic axis not
 *  counted); `periodic[a]` is 1 when the last node of axis a is followed by
 *  node 0, else 0. */
typedef struct vismo_block_placement {
  int64_t global_offset[3];
  int64_t global_dims[3];
  int32_t periodic[3];
  vismo_ownership ownership;
} vismo_block_placement;

/** The version of the library, "MAJOR.MINOR.PATCH", and its parts
 *  (any pointer may be null). */
const char* vismo_version(int* major, int* minor, int* patch);

/** The message of this thread's last failed call ("" when none failed). */
const char* vismo_last_error(void);

/** One process, from a YAML file (re-read when it changes) or YAML text. */
vismo_status vismo_create_from_file(const char* path, vismo_renderer** renderer);
vismo_status vismo_create_from_text(const char* yaml, vismo_renderer** renderer);

/** Collective over a communicator given as its Fortran handle (MPI_Fint,
 *  MPI_Comm_c2f of a C communicator, or a Fortran integer communicator or
 *  comm%MPI_VAL): rank 0 reads a file and every rank parses its text. vismo
 *  works on a duplicate of the communicator. For an MPI_Comm, see
 *  vismo/mpi/vismo_mpi.h. */
vismo_status vismo_create_from_file_fortran_comm(int fortran_comm, const char* path,
                                                 vismo_renderer** renderer);
vismo_status vismo_create_from_text_fortran_comm(int fortran_comm, const char* yaml,
                                                 vismo_renderer** renderer);

/** Registers (or replaces) this rank's `block_count` blocks of field `name`
 *  (the name the configuration uses; block_count may be 0). Views only: the
 *  arrays must stay allocated and unchanged during each publish. */
vismo_status vismo_add_field(vismo_renderer* renderer, const char* name, const vismo_block* blocks,
                             int block_count);

/** As vismo_add_field, with the place of each block in the global grid:
 *  `placements[b]` belongs to `blocks[b]` (null `placements` is
 *  vismo_add_field). Checked against the block: the owned nodes inside the
 *  global grid, a high ghost layer where a disjoint block renders the cell
 *  to its neighbour or across a periodic wrap; the message names the field
 *  and the global node. */
vismo_status vismo_add_field_placed(vismo_renderer* renderer, const char* name, const vismo_block* blocks,
                                    const vismo_block_placement* placements, int block_count);

/** Sets *due to 1 when any scene may be drawn at (step, time), else 0; the
 *  same answer on every rank, without communication. */
vismo_status vismo_due(const vismo_renderer* renderer, int64_t step, double time, int* due);

/** Renders every due scene from each of its views (collective); *image_count
 *  (may be null) receives how many images this publish made. */
vismo_status vismo_publish(vismo_renderer* renderer, int64_t step, double time, int* image_count);

/** Waits until every queued image is written (collective). */
vismo_status vismo_close(vismo_renderer* renderer);

/** Waits for pending output and frees the renderer (collective with a
 *  communicator); null is allowed. A write error not yet reported is
 *  returned. */
vismo_status vismo_destroy(vismo_renderer* renderer);

#ifdef __cplusplus
}
#endif

#endif /* VISMO_VISMO_H */
