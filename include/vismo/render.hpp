// The public calls that turn field blocks and a scene into an image.
#pragma once

#include <string>
#include <vector>

#include "vismo/field.hpp"
#include "vismo/field_set.hpp"
#include "vismo/image.hpp"
#include "vismo/scene.hpp"
#include "vismo/stats.hpp"

namespace vismo {

// Threads and the caller's arrays, for every call below:
// - Any number of host threads may render at once, the same scene and
//   field or different ones: a call shares no mutable state with another
//   (each starts its own workers; recycled buffers are per thread or
//   locked), and each returns the image it would return alone, bit for bit.
// - A call reads the caller's arrays in place from its start until it
//   returns (the survey reads them first, the marching again later); it
//   copies only blocks of disjoint ownership that lack ghost layers
//   (RenderOptions::fetch_ghost_layers). The arrays must not change
//   meanwhile: that is a data race, and a value written after the survey
//   checked it (a NaN, say) may reach the image unchecked. Between calls the simulation may write them freely;
//   nothing is kept from one call to the next.
// - On error every call throws a vismo::Error (InvalidArgument for bad
//   input, IoError for output that cannot be written, Error for memory that
//   cannot be had); an image file it writes holds the previous complete
//   image or the new one, never a part (write_image).
//   No call raises FE_INVALID, FE_DIVBYZERO or FE_OVERFLOW, so a host that
//   traps them (gfortran -ffpe-trap=invalid,zero,overflow) is not stopped.

/// An image and how it was made.
struct RenderResult {
  Image image;
  RenderStats stats;
};

/// Renders every block of this rank into a layer: premultiplied RGBA and
/// depth, no background, nothing written. This is what compositing across
/// ranks takes as input; render_blocks() finishes it for one process.
RenderResult render_local(const std::vector<AnyField>& blocks, const Scene& scene);
/// The same with several fields per block, which scene elements pick by name.
RenderResult render_local(const std::vector<FieldSet>& blocks, const Scene& scene);

/// Blends `background` under every pixel and makes the image opaque, on
/// `threads` threads (0: every core this process may use).
void flatten_onto_background(Image& image, Color background, int threads = 0);

/// Renders every block of this rank (disjoint boxes, e.g. the subdomains of a
/// Cartesian decomposition) into one image, blocks composited in visibility
/// order. Writes scene.output when it is set. Throws vismo::Error (naming the
/// field or key) on bad input; never renders garbage silently.
RenderResult render_blocks(const std::vector<AnyField>& blocks, const Scene& scene);
/// The same with several fields per block, which scene elements pick by name.
RenderResult render_blocks(const std::vector<FieldSet>& blocks, const Scene& scene);

/// One block with a scene.
template <class T>
Image render(const FieldView<T>& field, const Scene& scene) {
  return render_blocks({AnyField{field}}, scene).image;
}

/// One block with a useful default: an isosurface halfway through the
/// field's value range, seen from +z with the whole box in view.
Scene default_scene(const AnyField& field);

template <class T>
Image render(const FieldView<T>& field) {
  return render(field, default_scene(AnyField{field}));
}

/// A camera looking along -z at the centre of `box` from far enough that the
/// box fills most of a width x height image (30 degree vertical fov).
Camera default_camera(const Box3& box, int width, int height);

/// Names as used by the apps' --backend flag and in RenderStats::backend.
const char* backend_name(Backend backend);
/// Throws InvalidArgument for an unknown name.
Backend parse_backend(const std::string& name);
/// Backends compiled into this build, the default first.
std::vector<Backend> available_backends();

}  // namespace vismo
