// Stage 6 of a frame, output: the finished image written where the scene
// says, by one process or by the image's rank of many.
#pragma once

#include "vismo/communicator.hpp"
#include "vismo/image.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// Writes `image` to scene.output (nothing when it is empty); returns the
/// seconds it took.
double write_output(const Image& image, const Scene& scene);

/// write_output on rank `image_rank`, and every rank agreeing on whether
/// it worked (an error there is thrown on every rank), when `writes` (rank
/// 0's scene names an output); returns the seconds it took.
double write_output_on_rank(Communicator& comm, const Image& image, const Scene& scene, int image_rank,
                            bool writes);

}  // namespace vismo::detail
