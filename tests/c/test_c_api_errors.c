/* The C interface's errors: every bad input returns a status and a message
 * naming what was wrong (the field, the key, the call), never a crash; the
 * message is kept per thread. */
#include <pthread.h>
#include <stdlib.h>

#include "c_check.h"
#include "c_fields.h"

static const char* const kConfig =
    "image: {width: 8, height: 8}\n"
    "output: {directory: " VISMO_C_TEST_OUTPUT
    "/errors}\n"
    "scenes:\n"
    "  - name: s\n"
    "    isosurfaces: [{field: rho, level: 1}]\n"
    "    views: [{name: v}]\n";

static int version_is_reported(void) {
  int major = -1, minor = -1, patch = -1;
  const char* text = vismo_version(&major, &minor, &patch);
  char expected[64];
  snprintf(expected, sizeof expected, "%d.%d.%d", major, minor, patch);
  CHECK(major >= 0 && minor >= 0 && patch >= 0);
  CHECK(strcmp(text, expected) == 0);
  CHECK(vismo_version(NULL, NULL, NULL) == text);
  return 0;
}

static int bad_configuration_names_line_and_key(void) {
  vismo_renderer* r = (vismo_renderer*)&r; /* must be reset to null */
  CHECK(vismo_create_from_text("scenes:\n  - name: s\n    isosurface: []\n", &r) == VISMO_ERROR_CONFIG);
  CHECK(r == NULL);
  CHECK(last_error_mentions("3:5"));
  CHECK(last_error_mentions("scenes[0].isosurface"));
  CHECK(vismo_create_from_file("/nonexistent/vismo.yaml", &r) == VISMO_ERROR_CONFIG);
  CHECK(last_error_mentions("/nonexistent/vismo.yaml"));
  CHECK(vismo_create_from_text(NULL, &r) == VISMO_ERROR_INVALID_ARGUMENT);
  /* This program never initialises MPI (and vismo may be built without it). */
  CHECK(vismo_create_from_text_fortran_comm(0, kConfig, &r) == VISMO_ERROR_RUNTIME);
  CHECK(r == NULL);
  CHECK(last_error_mentions("MPI is not initialised") || last_error_mentions("built without MPI"));
  CHECK(vismo_create_from_text(kConfig, NULL) == VISMO_ERROR_INVALID_ARGUMENT);
  return 0;
}

static int null_renderer_is_refused_by_every_call(void) {
  int due = 0;
  CHECK(vismo_add_field(NULL, "rho", NULL, 0) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("vismo_add_field"));
  CHECK(vismo_due(NULL, 0, 0.0, &due) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(vismo_publish(NULL, 0, 0.0, NULL) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(vismo_close(NULL) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vismo_destroy(NULL));
  return 0;
}

/* Each broken description of an 6x5x4 block with one ghost layer is refused
 * with a message naming the field and what is wrong. */
static int bad_blocks_name_the_field(vismo_renderer* r) {
  static double values[6 * 5 * 4];
  const int64_t allocated[3] = {6, 5, 4};
  const int32_t one[3] = {1, 1, 1};
  const double origin[3] = {0, 0, 0};
  vismo_block b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);

  b.element_count = 6 * 5 * 4 - 1;
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho'") && last_error_mentions("119 elements"));
  CHECK(last_error_mentions("6x5x4 make 120"));

  b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  b.ghost_high[2] = 2; /* 4 - 1 - 2 = 1 owned node along z */
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho'") && last_error_mentions("1 owned nodes along z"));

  b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  b.ghost_low[0] = -1;
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("negative ghost width along x"));

  b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  b.allocated[1] = 0;
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("allocated extent 0 along y"));

  b = test_block(NULL, VISMO_FLOAT64, allocated, one, one, origin);
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' has a null data pointer"));

  b = test_block(values, (vismo_type)7, allocated, one, one, origin);
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("element type 7"));

  b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  b.spacing[1] = -1.0;
  CHECK(vismo_add_field(r, "rho", &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho'") && last_error_mentions("spacing"));

  CHECK(vismo_add_field(r, "rho", NULL, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho'"));
  CHECK(vismo_add_field(r, NULL, &b, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  return 0;
}

/* The 6x5x4 block with one ghost layer (4x3x2 owned nodes) placed in
 * global grids it does or does not fit, each refusal naming the field; on a
 * renderer of its own, as some placements are accepted. */
static int bad_placements_name_the_field(void) {
  static double values[6 * 5 * 4];
  const int64_t allocated[3] = {6, 5, 4};
  const int32_t one[3] = {1, 1, 1}, none[3] = {0, 0, 0};
  const double origin[3] = {0, 0, 0};
  vismo_block b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  const vismo_block_placement fits = {{2, 0, 0}, {8, 3, 2}, {1, 0, 0}, VISMO_OWNERSHIP_DISJOINT};
  vismo_block_placement p = fits;
  vismo_renderer* r = NULL;

  CHECK_OK(vismo_create_from_text(kConfig, &r));
  CHECK_OK(vismo_add_field_placed(r, "rho", &b, &p, 1));
  CHECK_OK(vismo_add_field_placed(r, "rho", &b, NULL, 1)); /* no placement, as vismo_add_field */

  memset(&p, 0, sizeof p); /* a placement left zeroed is no ownership */
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' has placement ownership 0"));

  p = fits;
  p.periodic[1] = 2;
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' has placement periodic flag 2 along y (0 or 1 expected)"));

  p = fits;
  p.global_offset[0] = 5; /* owned nodes 5..8 of 8 */
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' lies outside the global grid along x: owned nodes 5..8 of 8"));

  p = fits;
  p.global_offset[2] = -1;
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' lies outside the global grid along z"));

  /* Disjoint with a neighbour above along x but no high ghost layer there. */
  p = fits;
  p.periodic[0] = 0;
  b = test_block(values, VISMO_FLOAT64, allocated, one, one, origin);
  b.ghost_low[0] = 2;
  b.ghost_high[0] = 0;
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' needs a high ghost layer along x"));
  CHECK(last_error_mentions("block's first node"));

  /* The last block of a periodic axis renders the wrap cell from its ghost. */
  p.global_offset[0] = 4;
  p.periodic[0] = 1;
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho' needs a high ghost layer along x"));
  CHECK(last_error_mentions("periodic wrap"));
  p.periodic[0] = 0; /* not periodic: the last block needs no ghost above */
  CHECK_OK(vismo_add_field_placed(r, "rho", &b, &p, 1));

  /* Shared faces: only a periodic axis's last block needs one. */
  b = test_block(values, VISMO_FLOAT64, allocated, none, none, origin);
  p = fits;
  p.ownership = VISMO_OWNERSHIP_SHARED_FACES;
  p.periodic[0] = 0;
  p.global_offset[0] = 0;
  p.global_dims[1] = 5;
  p.global_dims[2] = 4;
  CHECK_OK(vismo_add_field_placed(r, "rho", &b, &p, 1));
  p.global_offset[0] = 2; /* the last block along x of 8 nodes */
  p.periodic[0] = 1;
  CHECK(vismo_add_field_placed(r, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("periodic wrap"));

  p = fits;
  CHECK(vismo_add_field_placed(NULL, "rho", &b, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("vismo_add_field_placed: the renderer is null"));
  CHECK(vismo_add_field_placed(r, "rho", NULL, &p, 1) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("field 'rho': vismo_add_field_placed got 1 blocks and a null block array"));
  CHECK_OK(vismo_destroy(r));
  return 0;
}

static int publish_without_the_field_names_it(vismo_renderer* r) {
  static double values[3 * 3 * 3];
  const int64_t allocated[3] = {3, 3, 3};
  const int32_t none[3] = {0, 0, 0};
  const double origin[3] = {0, 0, 0};
  const vismo_block b = test_block(values, VISMO_FLOAT64, allocated, none, none, origin);
  int due = -1;
  CHECK_OK(vismo_add_field(r, "temperature", &b, 1));
  CHECK_OK(vismo_due(r, 0, 0.0, &due));
  CHECK(due == 1);
  CHECK(vismo_due(r, 0, 0.0, NULL) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(vismo_publish(r, 0, 0.0, NULL) == VISMO_ERROR_INVALID_ARGUMENT);
  CHECK(last_error_mentions("no field 'rho' is registered"));
  return 0;
}

/* A thread whose calls fail sees its own message; the main thread's stays. */
static void* fail_on_another_thread(void* message_out) {
  vismo_renderer* r = NULL;
  vismo_create_from_text("image: {width: 0}\nscenes: []\n", &r);
  strncpy((char*)message_out, vismo_last_error(), 255);
  return NULL;
}

static int last_error_is_per_thread(void) {
  char other[256] = {0};
  pthread_t thread;
  CHECK(vismo_add_field(NULL, "main-thread-marker", NULL, 0) != VISMO_OK);
  CHECK(pthread_create(&thread, NULL, fail_on_another_thread, other) == 0);
  CHECK(pthread_join(thread, NULL) == 0);
  CHECK(strstr(other, "image.width") != NULL);
  CHECK(last_error_mentions("vismo_add_field"));
  CHECK(!last_error_mentions("image.width"));
  return 0;
}

int main(void) {
  vismo_renderer* r = NULL;
  if (version_is_reported() || bad_configuration_names_line_and_key() ||
      null_renderer_is_refused_by_every_call())
    return 1;
  CHECK_OK(vismo_create_from_text(kConfig, &r));
  CHECK(r != NULL);
  if (bad_blocks_name_the_field(r) || publish_without_the_field_names_it(r) || bad_placements_name_the_field())
    return 1;
  CHECK_OK(vismo_destroy(r));
  if (last_error_is_per_thread()) return 1;
  printf("c api errors: ok\n");
  return 0;
}
