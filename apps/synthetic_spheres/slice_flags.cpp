// Parsing the slice flags of synthetic_spheres.
#include "slice_flags.hpp"

#include <charconv>
#include <string>
#include <vector>

#include "vismo/colormap.hpp"
#include "vismo/error.hpp"

namespace vismo::spheres {

const char* const kSliceFlagsHelp =
    R"(Slices (an opaque, unlit cut through the sphere field, coloured by a colormap;
no marching: each ray meets the plane once):
  --slice A=V     the plane A = V for A in x, y, z, V in world units of the whole
                  domain ([0, P] x [0, 1] x [0, 1]), e.g. z=0.5
  --slice-plane px,py,pz,nx,ny,nz
                  the plane through point p with normal n (world units)
  --colormap NAME grey | viridis | plasma | coolwarm (default grey); with --volume
                  or --mixed it colours the volume too (default there: a red-orange glow)
  --range lo,hi   field values the colormap spans, clamped outside (grey: lo
                  black, hi white, linear between); default: the field's minimum
                  and maximum over the data
  With a slice and no --level the image is the slice alone (no isosurface);
  --level X adds the isosurface, which hides the slice where it is nearer.
)";

namespace {

std::vector<double> parse_numbers(std::string_view flag, std::string_view text, std::size_t count) {
  std::vector<double> out;
  std::string_view rest = text;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t comma = rest.find(',');
    if ((i + 1 < count) != (comma != std::string_view::npos))
      throw InvalidArgument(std::string(flag) + ": expected " + std::to_string(count) +
                            " comma-separated numbers, got '" + std::string(text) + "'");
    const std::string_view item = rest.substr(0, comma);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (ec != std::errc() || ptr != item.data() + item.size() || item.empty())
      throw InvalidArgument(std::string(flag) + ": '" + std::string(item) + "' is not a valid number");
    out.push_back(v);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return out;
}

}  // namespace

bool parse_slice_flag(std::string_view flag, std::string_view value, const Vec3d& domain_centre,
                      SliceFlags& flags) {
  if (flag == "--slice") {
    const std::size_t eq = value.find('=');
    const std::string_view axis_name = value.substr(0, eq);
    const int axis = axis_name == "x" ? 0 : axis_name == "y" ? 1 : axis_name == "z" ? 2 : -1;
    if (eq == std::string_view::npos || axis < 0)
      throw InvalidArgument("--slice: expected x=V, y=V or z=V, got '" + std::string(value) + "'");
    Plane plane;
    plane.point = domain_centre;
    plane.point[axis] = parse_numbers(flag, value.substr(eq + 1), 1)[0];
    plane.normal = Vec3d{0, 0, 0};
    plane.normal[axis] = 1.0;
    flags.plane = plane;
    flags.plane_text = std::string(value);
    return true;
  }
  if (flag == "--slice-plane") {
    const std::vector<double> v = parse_numbers(flag, value, 6);
    flags.plane = Plane{Vec3d{v[0], v[1], v[2]}, Vec3d{v[3], v[4], v[5]}};
    flags.plane_text = std::string(value);
    return true;
  }
  if (flag == "--colormap") {
    Colormap::named(std::string(value));  // names the known maps when unknown
    flags.colormap = std::string(value);
    flags.colormap_given = true;
    return true;
  }
  if (flag == "--range") {
    const std::vector<double> v = parse_numbers(flag, value, 2);
    if (!(v[0] <= v[1])) throw InvalidArgument("--range: expected lo <= hi, got '" + std::string(value) + "'");
    flags.range = ValueRange{v[0], v[1]};
    return true;
  }
  return false;
}

Slice make_slice(const SliceFlags& flags) {
  if (!flags.plane) throw InvalidArgument("make_slice: no --slice or --slice-plane given");
  Slice s;
  s.plane = *flags.plane;
  s.colormap = Colormap::named(flags.colormap);
  s.range = flags.range;
  return s;
}

}  // namespace vismo::spheres
