// The synthetic_spheres flags that describe an opaque slice (--slice,
// --slice-plane, --colormap, --range), parsed in one place so that every
// scene of the app (the slice alone, with the isosurface, the mixed scene)
// builds its slice the same way.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "vismo/scene.hpp"

namespace vismo::spheres {

/// What the slice flags said; `plane` is absent when no slice was asked for.
struct SliceFlags {
  std::optional<Plane> plane;
  std::string plane_text;  ///< the flag as given, e.g. "z=0.5", for reports
  std::string colormap = "grey";
  bool colormap_given = false;  ///< --colormap was on the command line (the volume then uses it too)
  std::optional<ValueRange> range;  ///< absent: the field's range over the data
};

/// The --help lines of the slice flags.
extern const char* const kSliceFlagsHelp;

/// Takes `flag` with its `value` when it is a slice flag (returns true);
/// `domain_centre` fills the coordinates --slice x=V leaves open. Throws
/// InvalidArgument naming the flag for a malformed value or unknown colormap.
bool parse_slice_flag(std::string_view flag, std::string_view value, const Vec3d& domain_centre,
                      SliceFlags& flags);

/// The opaque, unlit slice of the first field that the flags describe
/// (flags.plane must be set).
Slice make_slice(const SliceFlags& flags);

}  // namespace vismo::spheres
