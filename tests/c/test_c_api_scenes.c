/* Renders isosurfaces (fixed and mean + sigma levels), slices and volumes of
 * double and float blocks (one type per scene) with uneven ghost layers, and of a constant field,
 * from axis-aligned and orbit views, through the C interface. With --traps
 * the floating-point exceptions a simulation built with traps would raise
 * (invalid, divide by zero, overflow) are armed around every vismo call. */
#define _GNU_SOURCE
#include <fenv.h>
#include <stdlib.h>

#include "c_check.h"
#include "c_fields.h"

#define NX 14
#define NY 13
#define NZ 10

static const char* const kScenes =
    "image: {width: 24, height: 16}\n"
    "output: {directory: " VISMO_C_TEST_OUTPUT
    "/scenes, name: \"{scene}_{view}\", asynchronous: false}\n"
    "scenes:\n"
    "  - name: surface\n"
    "    isosurfaces: [{field: distance, level: 3}]\n"
    "    views: &axis_views\n"
    "      - {name: along_x, eye: [30, 6, 4], target: [6, 6, 4], up: [0, 0, 1]}\n"
    "      - {name: along_z, eye: [6, 6, 30], target: [6, 6, 4], up: [0, 1, 0]}\n"
    "      - {name: along_y, eye: [6, -30, 4], target: [6, 6, 4], up: [0, 0, 1]}\n"
    "      - {name: ring, count: 2, elevation: 30}\n"
    "  - name: surface_of_plain\n"
    "    isosurfaces: [{field: plain, level: 3}]\n"
    "    views: *axis_views\n"
    "  - name: statistic\n"
    "    isosurfaces: [{field: distance, sigmas: 1.0}, {field: distance, sigmas: -0.5, opacity: 0.5}]\n"
    "    views: *axis_views\n"
    "  - name: cut\n"
    "    slices: [{field: distance, point: [6, 6, 4], normal: [1, 0, 0]},\n"
    "             {field: distance, point: [6, 6, 4], normal: [0, 0, 1], opacity: 0.5}]\n"
    "    views: *axis_views\n"
    "  - name: fog\n"
    "    isosurfaces: [{field: density, sigmas: 0.5, opacity: 0.5}]\n"
    "    volume: {field: density, range: [0, 8], gaussian: {centre: 3, width: 1, peak: 2}, shading: true}\n"
    "    views: *axis_views\n"
    "  - name: flat\n"
    "    isosurfaces: [{field: constant, level: 1}, {field: constant, sigmas: 2}]\n"
    "    slices: [{field: constant, point: [6, 6, 4], normal: [0, 1, 0]}]\n"
    "    volume: {field: constant, range: [0, 2], extinction: [[0, 0], [2, 1]]}\n"
    "    views: *axis_views\n";

static const char* const kSceneNames[] = {"surface", "surface_of_plain", "statistic", "cut", "fog", "flat"};
#define SCENES 6
#define VIEWS 5
static const char* const kViewNames[] = {"along_x", "along_z", "along_y", "ring_0", "ring_1"};

static int traps_armed = 0;
static void arm(void) {
  if (traps_armed) feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
}
static void disarm(void) {
  if (traps_armed) fedisableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
}

/* The bytes of image scene_view.png into `bytes` (at most `capacity`); the
 * count, or 0 when the file is missing or empty. */
static size_t read_image(const char* scene, const char* view, unsigned char* bytes, size_t capacity) {
  char path[512];
  size_t count = 0;
  FILE* file;
  snprintf(path, sizeof path, "%s/scenes/%s_%s.png", VISMO_C_TEST_OUTPUT, scene, view);
  file = fopen(path, "rb");
  if (file != NULL) {
    count = fread(bytes, 1, capacity, file);
    fclose(file);
  }
  if (count == 0) fprintf(stderr, "missing image %s\n", path);
  return count;
}

/* Every image is there, and the field with uneven ghosts gives the same
 * pixels as the same values without ghosts. */
static int check_images(void) {
  static unsigned char image[1 << 16], plain[1 << 16];
  int s, v;
  for (s = 0; s < SCENES; ++s)
    for (v = 0; v < VIEWS; ++v) CHECK(read_image(kSceneNames[s], kViewNames[v], image, sizeof image) > 0);
  for (v = 0; v < VIEWS; ++v) {
    const size_t size = read_image("surface", kViewNames[v], image, sizeof image);
    CHECK(size == read_image("surface_of_plain", kViewNames[v], plain, sizeof plain));
    CHECK(memcmp(image, plain, size) == 0);
  }
  return 0;
}

int main(int argc, char** argv) {
  /* distance: doubles, ghosts 1 below and 2 above along x, 0 and 1 along y,
   * 2 and 2 along z; density: floats without ghosts; constant: doubles with
   * one ghost layer everywhere. The same owned nodes, NX x NY x NZ. */
  static double distance[(NX + 3) * (NY + 1) * (NZ + 4)];
  static float density[NX * NY * NZ];
  static double constant[(NX + 2) * (NY + 2) * (NZ + 2)];
  static double plain[NX * NY * NZ];
  const int64_t distance_extent[3] = {NX + 3, NY + 1, NZ + 4}, density_extent[3] = {NX, NY, NZ},
                constant_extent[3] = {NX + 2, NY + 2, NZ + 2};
  const int32_t distance_low[3] = {1, 0, 2}, distance_high[3] = {2, 1, 2}, none[3] = {0, 0, 0},
                one[3] = {1, 1, 1};
  const double origin[3] = {0, 0, 0}, centre[3] = {6.5, 6, 4.5};
  vismo_block blocks[4];
  vismo_renderer* r = NULL;
  int images = 0;
  size_t n;
  traps_armed = argc > 1 && strcmp(argv[1], "--traps") == 0;

  fill_distance(distance, distance_extent, distance_low, origin, centre);
  fill_distance(plain, density_extent, none, origin, centre);
  for (n = 0; n < sizeof density / sizeof density[0]; ++n) density[n] = (float)(8.0 - plain[n]);
  for (n = 0; n < sizeof constant / sizeof constant[0]; ++n) constant[n] = 1.0;
  blocks[0] = test_block(distance, VISMO_FLOAT64, distance_extent, distance_low, distance_high, origin);
  blocks[1] = test_block(density, VISMO_FLOAT32, density_extent, none, none, origin);
  blocks[2] = test_block(constant, VISMO_FLOAT64, constant_extent, one, one, origin);
  blocks[3] = test_block(plain, VISMO_FLOAT64, density_extent, none, none, origin);

  arm();
  CHECK_OK(vismo_create_from_text(kScenes, &r));
  CHECK_OK(vismo_add_field(r, "distance", &blocks[0], 1));
  CHECK_OK(vismo_add_field(r, "density", &blocks[1], 1));
  CHECK_OK(vismo_add_field(r, "constant", &blocks[2], 1));
  CHECK_OK(vismo_add_field(r, "plain", &blocks[3], 1));
  CHECK_OK(vismo_publish(r, 0, 0.0, &images));
  CHECK_OK(vismo_close(r));
  CHECK_OK(vismo_destroy(r));
  disarm();

  CHECK(images == SCENES * VIEWS);
  if (check_images()) return 1;
  printf("c api scenes%s: ok\n", traps_armed ? " with traps armed" : "");
  return 0;
}
