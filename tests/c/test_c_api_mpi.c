/* The C interface over MPI: renderers made from an MPI_Comm and from its
 * Fortran handle render a field split between the ranks (sharing the face
 * between them), and a bad configuration fails on every rank alike. */
#include <mpi.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "c_check.h"
#include "c_fields.h"
#include "vismo/mpi/vismo_mpi.h"

#define NODES_PER_RANK 8

static const char* const kConfig =
    "image: {width: 24, height: 16}\n"
    "output: {directory: " VISMO_C_TEST_OUTPUT
    "/mpi, name: \"{scene}_{view}_{step}\"}\n"
    "scenes:\n"
    "  - name: ball\n"
    "    trigger: {every_steps: 2}\n"
    "    isosurfaces: [{field: distance, level: 3}]\n"
    "    slices: [{field: distance, point: [4, 4, 4], normal: [0, 0, 1], opacity: 0.5}]\n"
    "    views: [{name: side, eye: [4, -30, 4], target: [4, 4, 4], up: [0, 0, 1]}, {name: orbit}]\n";

/* Renders steps 0 to 2 through `r` (images at steps 0 and 2 only) and checks
 * the files; rank k owns x from 7k to 7k + 7, so neighbours share a face. */
static int render_split_ball(vismo_renderer* r, int rank, int ranks) {
  static double values[NODES_PER_RANK * NODES_PER_RANK * NODES_PER_RANK];
  const int64_t allocated[3] = {NODES_PER_RANK, NODES_PER_RANK, NODES_PER_RANK};
  const int32_t none[3] = {0, 0, 0};
  const double origin[3] = {(double)(rank * (NODES_PER_RANK - 1)), 0, 0};
  const double centre[3] = {0.5 * (double)(ranks * (NODES_PER_RANK - 1)), 3.5, 3.5};
  const vismo_block block = test_block(values, VISMO_FLOAT64, allocated, none, none, origin);
  int step, due, images, total = 0;
  char path[512];
  struct stat info;
  fill_distance(values, allocated, none, origin, centre);
  CHECK_OK(vismo_add_field(r, "distance", &block, 1));
  for (step = 0; step <= 2; ++step) {
    CHECK_OK(vismo_due(r, step, 0.1 * step, &due));
    CHECK(due == (step % 2 == 0));
    if (!due) continue;
    CHECK_OK(vismo_publish(r, step, 0.1 * step, &images));
    total += images;
  }
  CHECK_OK(vismo_close(r));
  CHECK(total == 4);
  MPI_Barrier(MPI_COMM_WORLD);
  snprintf(path, sizeof path, "%s/mpi/ball_side_2.png", VISMO_C_TEST_OUTPUT);
  CHECK(stat(path, &info) == 0 && info.st_size > 0);
  return 0;
}

int main(int argc, char** argv) {
  int rank = 0, ranks = 1, failed = 0, any_failed = 0;
  vismo_renderer* r = NULL;
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);

  failed = vismo_create_from_text_comm(MPI_COMM_WORLD, kConfig, &r) != VISMO_OK;
  if (!failed) failed = render_split_ball(r, rank, ranks);
  if (!failed) failed = vismo_destroy(r) != VISMO_OK;

  r = NULL;
  if (!failed)
    failed = vismo_create_from_text_fortran_comm(MPI_Comm_c2f(MPI_COMM_WORLD), kConfig, &r) != VISMO_OK;
  if (!failed) failed = render_split_ball(r, rank, ranks);
  if (!failed) failed = vismo_destroy(r) != VISMO_OK;

  /* Every rank gets the configuration error with its place in the text. */
  if (!failed) {
    r = (vismo_renderer*)&r;
    failed = vismo_create_from_text_comm(MPI_COMM_WORLD, "scenes: 3\n", &r) != VISMO_ERROR_CONFIG ||
             r != NULL || !last_error_mentions("scenes");
  }
  if (!failed)
    failed = vismo_create_from_text_comm(MPI_COMM_NULL, kConfig, &r) != VISMO_ERROR_INVALID_ARGUMENT ||
             !last_error_mentions("MPI_COMM_NULL");
  if (failed) fprintf(stderr, "rank %d failed (last error: %s)\n", rank, vismo_last_error());

  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0 && !any_failed) printf("c api over %d ranks: ok\n", ranks);
  MPI_Finalize();
  return any_failed;
}
