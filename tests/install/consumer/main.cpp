// Renders a tiny sphere through the installed vismo package and checks a few pixels and an error.
#include <vismo/renderer.hpp>
#include <vismo/vismo.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

int main() {
  constexpr int n = 12;
  std::vector<double> values(n * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        values[static_cast<std::size_t>(i + n * (j + n * k))] =
            std::sqrt((i - 5.5) * (i - 5.5) + (j - 5.5) * (j - 5.5) + (k - 5.5) * (k - 5.5));
  const vismo::FieldView<double> field(values.data(), {n, n, n}, {0, 0, 0}, {1, 1, 1}, {}, "distance");

  vismo::Scene scene;
  scene.isosurfaces.push_back({4.0});
  scene.width = 32;
  scene.height = 16;
  scene.background = {0.0f, 0.0f, 1.0f};
  scene.camera = vismo::Camera::perspective({5.5, 5.5, 40}, {5.5, 5.5, 5.5}, {0, 1, 0}, 30);
  const vismo::Image image = vismo::render(field, scene);

  const std::size_t centre = image.index(16, 8), corner = image.index(0, 0);
  const float* rgba = image.rgba();
  // The centre faces the headlight: surface colour (1, 0.8, 0.3) at full brightness.
  const bool centre_ok = std::isfinite(image.depth()[centre]) && std::fabs(rgba[4 * centre] - 1.0f) < 0.02f &&
                         std::fabs(rgba[4 * centre + 1] - 0.8f) < 0.02f;
  const bool corner_ok = !std::isfinite(image.depth()[corner]) && rgba[4 * corner + 2] == 1.0f;

  // Errors cross the shared-library boundary as vismo::Error with the field's name.
  bool error_ok = false;
  try {
    vismo::FieldView<float>(nullptr, {n, n, n}, {0, 0, 0}, {1, 1, 1}, {}, "missing");
  } catch (const vismo::Error& e) {
    error_ok = std::string(e.what()).find("'missing'") != std::string::npos;
  }

  // Image output (a module a shared libvismo loads on first use) works from the install tree, and
  // its errors arrive as vismo::IoError.
  vismo::write_image(image, "consumer.png");
  const bool png_ok = std::ifstream("consumer.png", std::ios::binary).peek() == 0x89;  // PNG signature
  bool io_error_ok = false;
  try {
    vismo::write_image(image, "no-such-directory/consumer.png");
  } catch (const vismo::IoError& e) {
    io_error_ok = std::string(e.what()).find("no-such-directory") != std::string::npos;
  }

  // The in-situ component (vismo::insitu) parses its configuration with a yaml-cpp the consumer
  // never sees; its errors arrive as vismo::ConfigError with their place.
  bool config_error_ok = false;
  try {
    vismo::Renderer renderer(vismo::ConfigSource::text("scenes: 3\n"));
  } catch (const vismo::ConfigError& e) {
    config_error_ok = e.line() == 1 && e.key_path() == "scenes";
  }

  std::printf("vismo %s: centre %s, corner %s, error %s, png %s, io error %s, config error %s\n",
              VISMO_VERSION_STRING, centre_ok ? "ok" : "WRONG", corner_ok ? "ok" : "WRONG",
              error_ok ? "ok" : "WRONG", png_ok ? "ok" : "WRONG", io_error_ok ? "ok" : "WRONG",
              config_error_ok ? "ok" : "WRONG");
  if (!(centre_ok && corner_ok && error_ok && png_ok && io_error_ok && config_error_ok)) return 1;
  std::printf("vismo consumer: ok\n");
  return 0;
}
