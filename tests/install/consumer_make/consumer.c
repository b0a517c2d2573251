/* Renders a sphere of 12^3 nodes through the installed C interface, built by
 * a plain Makefile with pkg-config, and checks the image and a size error. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <vismo/vismo.h>

int main(void) {
  static double rho[12 * 12 * 12];
  vismo_block block = {0};
  vismo_renderer* r = NULL;
  int i, j, k, axis, images = 0, size_error_ok;
  FILE* image;
  for (k = 0; k < 12; ++k)
    for (j = 0; j < 12; ++j)
      for (i = 0; i < 12; ++i)
        rho[i + 12 * (j + 12 * k)] = sqrt((i - 5.5) * (i - 5.5) + (j - 5.5) * (j - 5.5) + (k - 5.5) * (k - 5.5));
  block.data = rho;
  block.type = VISMO_FLOAT64;
  block.element_count = 12 * 12 * 12 - 1;
  for (axis = 0; axis < 3; ++axis) {
    block.allocated[axis] = 12;
    block.spacing[axis] = 1.0;
  }
  if (vismo_create_from_text("image: {width: 16, height: 16}\n"
                             "output: {name: c_consumer}\n"
                             "scenes: [{name: s, isosurfaces: [{field: rho, level: 4}], views: [{name: v}]}]\n",
                             &r) != VISMO_OK) {
    fprintf(stderr, "vismo_create_from_text: %s\n", vismo_last_error());
    return 1;
  }
  size_error_ok = vismo_add_field(r, "rho", &block, 1) == VISMO_ERROR_INVALID_ARGUMENT &&
                  strstr(vismo_last_error(), "field 'rho'") != NULL;
  block.element_count = 12 * 12 * 12;
  if (vismo_add_field(r, "rho", &block, 1) != VISMO_OK || vismo_publish(r, 0, 0.0, &images) != VISMO_OK ||
      vismo_destroy(r) != VISMO_OK) {
    fprintf(stderr, "vismo: %s\n", vismo_last_error());
    return 1;
  }
  image = fopen("c_consumer.png", "rb");
  printf("vismo %s: image %s, size error %s, images %d\n", vismo_version(NULL, NULL, NULL), image ? "ok" : "WRONG",
         size_error_ok ? "ok" : "WRONG", images);
  if (image == NULL || !size_error_ok || images != 1) return 1;
  fclose(image);
  printf("vismo c consumer: ok\n");
  return 0;
}
