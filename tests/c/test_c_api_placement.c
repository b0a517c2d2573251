/* Blocks placed in a global grid that is periodic along x, through
 * vismo_add_field_placed: two blocks owning disjoint nodes with one ghost
 * layer, and two blocks sharing a face, draw bitwise the slices one block
 * of the whole grid draws (its last node along x a copy of node 0), the
 * cell between the blocks and the periodic wrap cell included. Without the
 * placements those cells are missing. With --traps the floating-point
 * exceptions invalid, divide by zero and overflow are armed around every
 * vismo call. */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdlib.h>

#include "c_check.h"
#include "c_fields.h"

#define N 12 /* global nodes along x, periodic */
#define NY 9
#define NZ 8
#define HALF (N / 2)

static int traps_armed = 0;

/* A smooth field, periodic along x with period N; a node beyond the grid
 * takes the value of the node it copies, bit for bit, as a halo exchange
 * would fill it. */
static double value_at(int64_t x, int64_t y, int64_t z) {
  const int64_t wrapped = ((x % N) + N) % N;
  return cos(2.0 * M_PI * (double)wrapped / N) * (0.5 + 0.05 * (double)y) + 0.02 * (double)z;
}

/* Fills a block whose array starts at global node x = first_x (x beyond the
 * grid wraps: the values are periodic) and spans all of y and z. */
static void fill(double* values, int64_t first_x, int64_t nx) {
  int64_t i, j, k;
  for (k = 0; k < NZ; ++k)
    for (j = 0; j < NY; ++j)
      for (i = 0; i < nx; ++i) values[i + nx * (j + NY * k)] = value_at(first_x + i, j, k);
}

/* Renders `count` blocks of field f through a renderer of its own, its
 * images named after `label`. */
static int render(const char* label, const vismo_block* blocks, const vismo_block_placement* placements,
                  int count) {
  char config[1024];
  vismo_renderer* r = NULL;
  int images = 0;
  snprintf(config, sizeof config,
           "image: {width: 40, height: 32}\n"
           "output: {directory: %s/placement, name: \"{scene}_{view}_%s\", asynchronous: false}\n"
           "scenes:\n"
           "  - name: cut\n"
           "    slices: [{field: f, point: [6, 4, 3.5], normal: [0, 0, 1], range: [-1, 1]},\n"
           "             {field: f, point: [6, 4, 3.5], normal: [0, 1, 0], range: [-1, 1], opacity: 0.5}]\n"
           "    views:\n"
           "      - {name: top, eye: [6, 4, 40], target: [6, 4, 3.5], up: [0, 1, 0]}\n"
           "      - {name: oblique, eye: [26, -16, 24], target: [6, 4, 3.5], up: [0, 0, 1]}\n",
           VISMO_C_TEST_OUTPUT, label);
  if (traps_armed) feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  CHECK_OK(vismo_create_from_text(config, &r));
  CHECK_OK(vismo_add_field_placed(r, "f", blocks, placements, count));
  CHECK_OK(vismo_publish(r, 0, 0.0, &images));
  CHECK_OK(vismo_destroy(r));
  if (traps_armed) fedisableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  CHECK(images == 2);
  return 0;
}

/* Whether image cut_VIEW_LABEL.png has the bytes of cut_VIEW_whole.png. */
static int same_as_whole(const char* view, const char* label) {
  static unsigned char expected[1 << 16], actual[1 << 16];
  char path[512];
  size_t sizes[2] = {0, 0};
  const char* labels[2] = {"whole", label};
  unsigned char* bytes[2] = {expected, actual};
  int i;
  for (i = 0; i < 2; ++i) {
    FILE* file;
    snprintf(path, sizeof path, "%s/placement/cut_%s_%s.png", VISMO_C_TEST_OUTPUT, view, labels[i]);
    file = fopen(path, "rb");
    if (file == NULL) {
      fprintf(stderr, "missing image %s\n", path);
      return 0;
    }
    sizes[i] = fread(bytes[i], 1, sizeof expected, file);
    fclose(file);
  }
  return sizes[0] > 0 && sizes[0] == sizes[1] && memcmp(expected, actual, sizes[0]) == 0;
}

int main(int argc, char** argv) {
  /* The whole grid: N + 1 nodes along x, node N the copy of node 0. */
  static double whole[(N + 1) * NY * NZ];
  /* Disjoint: nodes 0..5 and 6..11, each with one ghost layer along x. */
  static double low[(HALF + 2) * NY * NZ], high[(HALF + 2) * NY * NZ];
  /* Shared faces: nodes 0..6, and 6..11 with the wrap copy of node 0 as ghost. */
  static double first[(HALF + 1) * NY * NZ], second[(HALF + 1) * NY * NZ];
  const int64_t whole_extent[3] = {N + 1, NY, NZ}, disjoint_extent[3] = {HALF + 2, NY, NZ},
                shared_extent[3] = {HALF + 1, NY, NZ};
  const int32_t none[3] = {0, 0, 0}, ghost_x[3] = {1, 0, 0};
  const double origin_low[3] = {0, 0, 0}, origin_high[3] = {HALF, 0, 0};
  vismo_block blocks[2];
  vismo_block_placement placements[2] = {{{0, 0, 0}, {N, NY, NZ}, {1, 0, 0}, VISMO_OWNERSHIP_DISJOINT},
                                         {{HALF, 0, 0}, {N, NY, NZ}, {1, 0, 0}, VISMO_OWNERSHIP_DISJOINT}};
  const char* views[2] = {"top", "oblique"};
  int v;
  traps_armed = argc > 1 && strcmp(argv[1], "--traps") == 0;

  fill(whole, 0, N + 1);
  blocks[0] = test_block(whole, VISMO_FLOAT64, whole_extent, none, none, origin_low);
  if (render("whole", blocks, NULL, 1)) return 1;

  fill(low, -1, HALF + 2);
  fill(high, HALF - 1, HALF + 2);
  blocks[0] = test_block(low, VISMO_FLOAT64, disjoint_extent, ghost_x, ghost_x, origin_low);
  blocks[1] = test_block(high, VISMO_FLOAT64, disjoint_extent, ghost_x, ghost_x, origin_high);
  if (render("disjoint", blocks, placements, 2)) return 1;
  /* The same blocks unplaced: each renders its owned nodes only. */
  if (render("disjoint_unplaced", blocks, NULL, 2)) return 1;

  fill(first, 0, HALF + 1);
  fill(second, HALF, HALF + 1);
  blocks[0] = test_block(first, VISMO_FLOAT64, shared_extent, none, none, origin_low);
  blocks[1] = test_block(second, VISMO_FLOAT64, shared_extent, none, ghost_x, origin_high);
  placements[0].ownership = placements[1].ownership = VISMO_OWNERSHIP_SHARED_FACES;
  if (render("shared", blocks, placements, 2)) return 1;

  for (v = 0; v < 2; ++v) {
    CHECK(same_as_whole(views[v], "disjoint"));
    CHECK(same_as_whole(views[v], "shared"));
    CHECK(!same_as_whole(views[v], "disjoint_unplaced"));
  }
  printf("c api placement%s: ok\n", traps_armed ? " with traps armed" : "");
  return 0;
}
