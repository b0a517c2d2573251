// Output of a frame through the image writer (OpenImageIO, loaded on first use).
#include "frame/output.hpp"

#include <exception>
#include <string>

#include "frame/agree.hpp"
#include "frame/plan.hpp"
#include "vismo/image_io.hpp"

namespace vismo::detail {

double write_output(const Image& image, const Scene& scene) {
  if (scene.output.empty()) return 0.0;
  const FrameClock::time_point start = FrameClock::now();
  write_image(image, scene.output, scene.output_options);
  return seconds_since(start);
}

double write_output_on_rank(Communicator& comm, const Image& image, const Scene& scene, int image_rank,
                            bool writes) {
  if (!writes) return 0.0;
  const FrameClock::time_point start = FrameClock::now();
  std::string error;
  if (comm.rank() == image_rank) {
    try {
      write_image(image, scene.output, scene.output_options);
    } catch (...) {
      error = what_of(std::current_exception());
    }
  }
  agree_and_gather(comm, error, {});
  return seconds_since(start);
}

}  // namespace vismo::detail
