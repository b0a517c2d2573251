// Colormap interpolation and validation; the built-in maps' control points.
#include "vismo/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vismo/error.hpp"

namespace vismo {

Colormap::Colormap() : stops_{{0.0, Color{0, 0, 0}}, {1.0, Color{1, 1, 1}}} {}

Colormap::Colormap(std::vector<ColorStop> stops) : stops_(std::move(stops)) {
  if (stops_.empty()) throw InvalidArgument("colormap: at least one control point is needed");
  for (std::size_t k = 0; k < stops_.size(); ++k) {
    const ColorStop& s = stops_[k];
    const std::string key = "colormap stop " + std::to_string(k);
    if (!(std::isfinite(s.position) && s.position >= 0.0 && s.position <= 1.0))
      throw InvalidArgument(key + ": position must lie in [0, 1], got " + std::to_string(s.position));
    if (k > 0 && s.position < stops_[k - 1].position)
      throw InvalidArgument(key + ": positions must not decrease");
    for (float c : {s.color.r, s.color.g, s.color.b})
      if (!(std::isfinite(c) && c >= 0.0f)) throw InvalidArgument(key + ": colour must be finite and non-negative");
  }
}

Color Colormap::at(double u) const {
  if (!std::isgreater(u, 0.0)) u = 0.0;  // NaN too, without raising FE_INVALID
  if (u > 1.0) u = 1.0;
  if (u <= stops_.front().position) return stops_.front().color;
  if (u >= stops_.back().position) return stops_.back().color;
  // First stop beyond u; the one before it is at or below u.
  const auto hi = std::upper_bound(stops_.begin(), stops_.end(), u,
                                   [](double v, const ColorStop& s) { return v < s.position; });
  const ColorStop& b = *hi;
  const ColorStop& a = *(hi - 1);
  const double span = b.position - a.position;
  const float w = span > 0.0 ? static_cast<float>((u - a.position) / span) : 1.0f;
  return Color{a.color.r + w * (b.color.r - a.color.r), a.color.g + w * (b.color.g - a.color.g),
               a.color.b + w * (b.color.b - a.color.b)};
}

namespace {

// Control points of the published maps, chosen (fewest stops, positions
// where the map bends) so that linear interpolation between them stays
// within 0.45/255 of the map's 256-entry table in every channel. Colours
// are the published display values: vismo writes colour values straight to
// 8 bits (no transfer curve), so an image shows the published map.

// viridis and plasma (van der Walt and Smith, matplotlib 1.5, 2015).
std::vector<ColorStop> viridis_stops() {
  return {
    {0.000000, {0.267004f, 0.004874f, 0.329415f}},
    {0.023529, {0.274952f, 0.037752f, 0.364543f}},
    {0.066667, {0.282656f, 0.100196f, 0.422160f}},
    {0.113725, {0.280868f, 0.160771f, 0.472899f}},
    {0.160784, {0.269308f, 0.218818f, 0.509577f}},
    {0.211765, {0.248629f, 0.278775f, 0.534556f}},
    {0.274510, {0.218130f, 0.347432f, 0.550038f}},
    {0.380392, {0.171176f, 0.452530f, 0.557965f}},
    {0.478431, {0.135066f, 0.544853f, 0.554029f}},
    {0.537255, {0.120092f, 0.600104f, 0.542530f}},
    {0.572549, {0.122312f, 0.633153f, 0.530398f}},
    {0.603922, {0.137339f, 0.662252f, 0.515571f}},
    {0.635294, {0.166383f, 0.690856f, 0.496502f}},
    {0.670588, {0.214000f, 0.722114f, 0.469588f}},
    {0.709804, {0.281477f, 0.755203f, 0.432552f}},
    {0.752941, {0.369214f, 0.788888f, 0.382914f}},
    {0.803922, {0.487026f, 0.823929f, 0.312321f}},
    {0.862745, {0.636902f, 0.856542f, 0.216620f}},
    {0.913725, {0.772852f, 0.877868f, 0.131109f}},
    {0.933333, {0.824940f, 0.884720f, 0.106217f}},
    {0.949020, {0.866013f, 0.889868f, 0.095953f}},
    {0.964706, {0.906311f, 0.894855f, 0.098125f}},
    {0.980392, {0.945636f, 0.899815f, 0.112838f}},
    {1.000000, {0.993248f, 0.906157f, 0.143936f}}};
}

std::vector<ColorStop> plasma_stops() {
  return {
    {0.000000, {0.050383f, 0.029803f, 0.527975f}},
    {0.011765, {0.086222f, 0.026125f, 0.542658f}},
    {0.035294, {0.140603f, 0.021687f, 0.566959f}},
    {0.078431, {0.221197f, 0.016497f, 0.602083f}},
    {0.137255, {0.318856f, 0.007576f, 0.637640f}},
    {0.188235, {0.399411f, 0.000859f, 0.656133f}},
    {0.231373, {0.465550f, 0.004545f, 0.660139f}},
    {0.262745, {0.512206f, 0.018833f, 0.655209f}},
    {0.290196, {0.551715f, 0.043136f, 0.645277f}},
    {0.337255, {0.615812f, 0.094564f, 0.617140f}},
    {0.403922, {0.697324f, 0.169573f, 0.560919f}},
    {0.482353, {0.779604f, 0.258078f, 0.487539f}},
    {0.572549, {0.859750f, 0.360588f, 0.406917f}},
    {0.658824, {0.923287f, 0.463251f, 0.332801f}},
    {0.729412, {0.963203f, 0.553865f, 0.271909f}},
    {0.792157, {0.986345f, 0.640969f, 0.217948f}},
    {0.847059, {0.994474f, 0.722691f, 0.174381f}},
    {0.890196, {0.991209f, 0.790537f, 0.149377f}},
    {0.921569, {0.982653f, 0.841812f, 0.142303f}},
    {0.956863, {0.966271f, 0.901249f, 0.148180f}},
    {0.980392, {0.951726f, 0.941671f, 0.152925f}},
    {0.992157, {0.944152f, 0.961916f, 0.146861f}},
    {0.996078, {0.941896f, 0.968590f, 0.140956f}},
    {1.000000, {0.940015f, 0.975158f, 0.131326f}}};
}

// Moreland's diverging cool-warm map ("Diverging Color Maps for Scientific
// Visualization", 2009): Msh interpolation from sRGB (59, 76, 192) through
// an unsaturated white (M = 88) to sRGB (180, 4, 38), sampled at 1024
// points and thinned as above.
std::vector<ColorStop> coolwarm_stops() {
  return {
    {0.000000, {0.231405f, 0.298039f, 0.752943f}},
    {0.056696, {0.298065f, 0.396111f, 0.836614f}},
    {0.108504, {0.362659f, 0.482394f, 0.899782f}},
    {0.158358, {0.427995f, 0.560935f, 0.946935f}},
    {0.206256, {0.493007f, 0.630803f, 0.978565f}},
    {0.253177, {0.557818f, 0.692600f, 0.995897f}},
    {0.300098, {0.622542f, 0.746588f, 0.999406f}},
    {0.347019, {0.685851f, 0.791643f, 0.989100f}},
    {0.394917, {0.747568f, 0.827387f, 0.964657f}},
    {0.444770, {0.807073f, 0.852633f, 0.924974f}},
    {0.495601, {0.861087f, 0.865004f, 0.870642f}},
    {0.511241, {0.877780f, 0.860104f, 0.849580f}},
    {0.558162, {0.920994f, 0.830767f, 0.781070f}},
    {0.606061, {0.951109f, 0.789358f, 0.707696f}},
    {0.653959, {0.967246f, 0.737103f, 0.632425f}},
    {0.701857, {0.969610f, 0.674854f, 0.556749f}},
    {0.750733, {0.958145f, 0.601965f, 0.480528f}},
    {0.800587, {0.932502f, 0.518746f, 0.405162f}},
    {0.852395, {0.891669f, 0.423269f, 0.330661f}},
    {0.906158, {0.835078f, 0.313331f, 0.258667f}},
    {0.945259, {0.785601f, 0.222261f, 0.210311f}},
    {0.969697, {0.751429f, 0.154538f, 0.181982f}},
    {0.984360, {0.729811f, 0.103437f, 0.165725f}},
    {0.993157, {0.716458f, 0.062268f, 0.156247f}},
    {1.000000, {0.705880f, 0.015813f, 0.149021f}}};
}

}  // namespace

Colormap Colormap::named(const std::string& name) {
  if (name == "grey" || name == "gray") return Colormap();
  if (name == "viridis") return Colormap(viridis_stops());
  if (name == "plasma") return Colormap(plasma_stops());
  if (name == "coolwarm") return Colormap(coolwarm_stops());
  std::string known;
  for (const std::string& n : colormap_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgument("colormap '" + name + "': unknown (known: " + known + ")");
}

std::vector<std::string> colormap_names() { return {"grey", "viridis", "plasma", "coolwarm"}; }

}  // namespace vismo
