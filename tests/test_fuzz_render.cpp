// A seeded fuzzer, bounded by a case count, of render_blocks: random field shapes, strides, ghost widths and
// values (NaN, infinities, denormals, extremes, in the interior and the ghosts), random scenes
// (isosurfaces, slices with and without ranges, volumes, lighting, background), options and cameras.
// Every render must throw a vismo::Error or return an image without a NaN: no other exception, no
// crash, no hang (CTest's timeout), no garbage.
//
// VISMO_FUZZ_SEED (default 18) and VISMO_FUZZ_CASES (default 2000) choose the run: cases seed,
// seed + 1, ... are checked, the same ones on any machine at any load (a count, not a time budget,
// so how fast the machine is never decides what is checked). The seed of a failing case is
// printed, and VISMO_FUZZ_SEED=<it> VISMO_FUZZ_CASES=1 replays it alone.
#include <fenv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vismo/vismo.hpp"

namespace {

using Rng = std::mt19937_64;

long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::strtol(v, nullptr, 10) : fallback;
}

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int between(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool chance(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }
// 10^u for u uniform in [lo, hi]: magnitudes spread over decades.
double decades(Rng& rng, double lo, double hi) { return std::pow(10.0, uniform(rng, lo, hi)); }

// A value a careful tester would try in place of a node's: the special ones float and double hold.
double special_value(Rng& rng) {
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             1e-40,   // a float denormal
                             1e-310,  // a double denormal, 0 in float
                             3e38,
                             1e39,  // overflows float
                             -1e300,
                             0.0};
  return specials[between(rng, 0, static_cast<int>(std::size(specials)) - 1)];
}

// One case: a field (its storage and layout), a scene, and a description for the failure message.
struct Case {
  std::vector<float> floats;
  std::vector<double> doubles;
  vismo::Dims3 dims;
  vismo::FieldLayout layout;
  vismo::Vec3d origin, spacing;
  vismo::Scene scene;
  std::ostringstream what;

  vismo::AnyField field() const {
    if (!doubles.empty()) return vismo::FieldView<double>(doubles.data(), dims, origin, spacing, layout, "f");
    return vismo::FieldView<float>(floats.data(), dims, origin, spacing, layout, "f");
  }
};

// A smooth field (a sphere's distance plus a ripple) scaled by `scale`, on a random layout: x
// fastest or z fastest, rows padded or not, ghost layers 0 to 2; a few nodes (maybe ghosts) replaced
// by special values.
void make_field(Rng& rng, Case& c) {
  c.dims = {between(rng, 2, 11), between(rng, 2, 11), between(rng, 2, 11)};
  const int g = between(rng, 0, 2);
  const std::int64_t ax = c.dims.x + 2 * g + (chance(rng, 0.3) ? between(rng, 1, 3) : 0);
  const std::int64_t ay = c.dims.y + 2 * g, az = c.dims.z + 2 * g;
  const bool z_fastest = chance(rng, 0.2);
  c.layout.ghost = g;
  c.layout.strides = z_fastest ? vismo::Strides3{ay * az, az, 1} : vismo::Strides3{1, ax, ax * ay};
  const std::size_t size = static_cast<std::size_t>(ax * ay * az);
  const double scale = chance(rng, 0.2) ? decades(rng, -45, 40) : uniform(rng, 0.5, 2.0);
  const double spacing_scale = chance(rng, 0.2) ? decades(rng, -42, 35) : uniform(rng, 0.05, 3.0);
  c.spacing = {spacing_scale * uniform(rng, 0.5, 2), spacing_scale * uniform(rng, 0.5, 2),
               spacing_scale * uniform(rng, 0.5, 2)};
  c.origin = {uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2)};
  std::vector<double> v(size, 0.0);
  const double cx = uniform(rng, 0, 1), cy = uniform(rng, 0, 1), cz = uniform(rng, 0, 1);
  for (std::int64_t k = -g; k < c.dims.z + g; ++k)
    for (std::int64_t j = -g; j < c.dims.y + g; ++j)
      for (std::int64_t i = -g; i < c.dims.x + g; ++i) {
        const double x = static_cast<double>(i) / static_cast<double>(c.dims.x - 1) - cx;
        const double y = static_cast<double>(j) / static_cast<double>(c.dims.y - 1) - cy;
        const double z = static_cast<double>(k) / static_cast<double>(c.dims.z - 1) - cz;
        const std::int64_t at = (i + g) * c.layout.strides.x + (j + g) * c.layout.strides.y + (k + g) * c.layout.strides.z;
        v[static_cast<std::size_t>(at)] = scale * (std::sqrt(x * x + y * y + z * z) + 0.1 * std::sin(7 * x + 3 * y));
      }
  const int specials = chance(rng, 0.35) ? between(rng, 1, 3) : 0;
  for (int s = 0; s < specials; ++s) v[static_cast<std::size_t>(between(rng, 0, static_cast<int>(size) - 1))] = special_value(rng);
  c.what << "dims " << c.dims.x << "x" << c.dims.y << "x" << c.dims.z << " ghost " << g << (z_fastest ? " z-fastest" : "")
         << " scale " << scale << " spacing " << spacing_scale << " specials " << specials;
  if (chance(rng, 0.5)) {
    c.doubles = std::move(v);
    c.what << " double";
  } else {
    c.floats.resize(size);
    for (std::size_t n = 0; n < size; ++n) c.floats[n] = static_cast<float>(v[n]);
  }
}

vismo::Color random_color(Rng& rng) {
  if (chance(rng, 0.05)) return {static_cast<float>(special_value(rng)), 0.5f, 0.5f};
  return {static_cast<float>(uniform(rng, 0, 1)), static_cast<float>(uniform(rng, 0, 1)),
          static_cast<float>(uniform(rng, 0, 1))};
}

// Levels, slices and a volume in the field's value range (scaled as it is), sometimes outside it or
// special; options and camera anywhere, legal or not.
void make_scene(Rng& rng, Case& c, const std::vector<vismo::Backend>& backends) {
  vismo::Scene& s = c.scene;
  const vismo::Box3 box = vismo::field_bounds(c.field());
  const vismo::Vec3d centre = (box.lo + box.hi) * 0.5, extent = box.hi - box.lo;
  const double size = std::max({extent.x, extent.y, extent.z, 1e-300});
  const auto value_range = std::visit(
      [](const auto& f) {
        double lo = 1e300, hi = -1e300;
        for (std::int64_t k = 0; k < f.dims().z; ++k)
          for (std::int64_t j = 0; j < f.dims().y; ++j)
            for (std::int64_t i = 0; i < f.dims().x; ++i)
              if (std::isfinite(static_cast<double>(f(i, j, k)))) {
                lo = std::min(lo, static_cast<double>(f(i, j, k)));
                hi = std::max(hi, static_cast<double>(f(i, j, k)));
              }
        return std::pair<double, double>{lo, hi};
      },
      c.field());
  const auto level = [&] {
    if (chance(rng, 0.05)) return special_value(rng);
    return value_range.first + uniform(rng, -0.1, 1.1) * (value_range.second - value_range.first);
  };
  const int isos = between(rng, 0, 3);
  for (int k = 0; k < isos; ++k) {
    vismo::Isosurface iso{level()};
    iso.color = random_color(rng);
    iso.opacity = chance(rng, 0.3) ? static_cast<float>(uniform(rng, 0, 1)) : 1.0f;
    s.isosurfaces.push_back(iso);
  }
  const int slices = between(rng, 0, 2);
  for (int k = 0; k < slices; ++k) {
    vismo::Slice slice;
    slice.plane.point = centre + vismo::Vec3d{uniform(rng, -0.6, 0.6) * extent.x, 0, 0};
    slice.plane.normal = {uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    if (chance(rng, 0.5)) slice.range = vismo::ValueRange{value_range.first, value_range.second};
    slice.opacity = chance(rng, 0.3) ? static_cast<float>(uniform(rng, 0.1, 1)) : 1.0f;
    s.slices.push_back(slice);
  }
  if (chance(rng, 0.3) || (isos == 0 && slices == 0)) {
    vismo::TransferFunction tf;
    tf.range_lo = value_range.first;
    tf.range_hi = value_range.second > value_range.first ? value_range.second : value_range.first + 1;
    const double sigma = chance(rng, 0.15) ? decades(rng, 10, 310) : decades(rng, -2, 2);
    tf.extinction = {{tf.range_lo, 0.0}, {0.5 * (tf.range_lo + tf.range_hi), sigma}, {tf.range_hi, 0.0}};
    tf.unit_distance = chance(rng, 0.1) ? decades(rng, -40, 40) : size;
    s.volume = vismo::Volume{"", tf, chance(rng, 0.5)};
  }
  vismo::RenderOptions& o = s.options;
  o.step = chance(rng, 0.1) ? static_cast<float>(decades(rng, -40, 0)) : static_cast<float>(uniform(rng, 0.2, 2));
  o.volume_step = o.step;
  o.stepping = chance(rng, 0.5) ? vismo::Stepping::fixed : vismo::Stepping::adaptive;
  o.refinement = static_cast<vismo::HitRefinement>(between(rng, 0, 3));
  o.hit_correction = chance(rng, 0.5) ? vismo::HitCorrection::none : vismo::HitCorrection::quadratic;
  o.normals = static_cast<vismo::NormalMode>(between(rng, 0, 2));
  o.hit_arithmetic = chance(rng, 0.2) ? vismo::HitArithmetic::float64 : vismo::HitArithmetic::float32;
  o.block_size = between(rng, 0, 6);
  o.threads = between(rng, 1, 2);
  o.jitter = chance(rng, 0.2);
  o.backend = backends[static_cast<std::size_t>(between(rng, 0, static_cast<int>(backends.size()) - 1))];
  s.lighting.ambient = chance(rng, 0.05) ? static_cast<float>(special_value(rng)) : 0.2f;
  s.background = random_color(rng);
  s.width = between(rng, 1, 40);
  s.height = between(rng, 1, 24);
  const vismo::Vec3d dir{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
  // Axis-aligned views now and then: zero direction components.
  const vismo::Vec3d view = chance(rng, 0.25) ? vismo::Vec3d{0, 0, 1} : dir;
  const vismo::Vec3d eye = centre + view * (size * uniform(rng, 0.3, 6));
  if (chance(rng, 0.3))
    s.camera = vismo::Camera::orthographic(eye, centre, {0, 1, 0}, size * uniform(rng, 0.5, 3));
  else
    s.camera = vismo::Camera::perspective(eye, centre, {0, 1, 0}, uniform(rng, 5, 120));
  // Drawn last, so that every earlier draw, and so each case found before it, stays as it was.
  o.volume_integration = static_cast<vismo::VolumeIntegration>(between(rng, 0, 2));
  c.what << " isos " << isos << " slices " << slices << (s.volume ? " volume" : "") << " step " << o.step
         << " integration " << static_cast<int>(o.volume_integration) << " backend " << vismo::backend_name(o.backend) << " image " << s.width << "x" << s.height;
}

// The fuzzer's own arithmetic on special values (NaN levels, 1e39 converted to float, ...) is
// not vismo's: under VISMO_TRAP_FP=1 it runs with the traps off, and only the render with the
// traps the environment armed, so a trapped run checks that no render raises one.
class TrapsOffInScope {
 public:
  TrapsOffInScope() : armed_(fegetexcept()) { fedisableexcept(FE_ALL_EXCEPT); }
  ~TrapsOffInScope() {
    feclearexcept(FE_ALL_EXCEPT);
    if (armed_ > 0) feenableexcept(armed_);
  }
  TrapsOffInScope(const TrapsOffInScope&) = delete;
  TrapsOffInScope& operator=(const TrapsOffInScope&) = delete;

 private:
  int armed_;
};

// Renders case `case_seed`: true for a clear error, false for an image (which must hold no NaN);
// any other exception fails the test.
bool check_case(std::uint64_t case_seed, const std::vector<vismo::Backend>& backends, double& slowest) {
  Rng rng(case_seed);
  Case c;
  c.what << "case seed " << case_seed << ": ";
  const auto t0 = std::chrono::steady_clock::now();
  bool refused = false;
  try {
    {
      const TrapsOffInScope tester_arithmetic;
      make_field(rng, c);
      make_scene(rng, c, backends);
    }
    // VISMO_FUZZ_VERBOSE=1 names each case before its render: a case that ends the process (a
    // trap in a host without the handler) is then the last one printed.
    if (env_or("VISMO_FUZZ_VERBOSE", 0) != 0) std::fprintf(stderr, "%s\n", c.what.str().c_str());
    const vismo::RenderResult r = vismo::render_blocks({c.field()}, c.scene);
    for (std::size_t p = 0; p < 4 * r.image.pixel_count(); ++p)
      if (std::isnan(r.image.rgba()[p])) {
        ADD_FAILURE() << c.what.str() << ": NaN in channel " << p % 4 << " of pixel " << p / 4;
        break;
      }
  } catch (const vismo::Error&) {
    refused = true;
  } catch (const std::exception& e) {
    ADD_FAILURE() << c.what.str() << ": not a vismo::Error: " << e.what();
  }
  slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return refused;
}

TEST(Fuzz, EveryRenderThrowsAVismoErrorOrReturnsAnImageWithoutNaN) {
  const auto seed = static_cast<std::uint64_t>(env_or("VISMO_FUZZ_SEED", 18));
  const long cases = env_or("VISMO_FUZZ_CASES", 2000);
  const std::vector<vismo::Backend> backends = vismo::available_backends();
  long errors = 0;
  double slowest = 0;
  for (long n = 0; n < cases && !HasFailure(); ++n)
    if (check_case(seed + static_cast<std::uint64_t>(n), backends, slowest)) ++errors;
  std::printf("fuzz: seed %llu, %ld cases, %ld clear errors, %ld images; slowest case %.3f s\n",
              static_cast<unsigned long long>(seed), cases, errors, cases - errors, slowest);
  RecordProperty("cases", static_cast<int>(cases));
}

// The cases the fuzzer found (docs/reliability.md), replayed whatever the seed and count above:
// 2277 and 100838 (value tables narrower than float inverts), 108082 (a 3e38 node beside values
// near 1, whose extrapolation a voxel beyond the grid overflowed float: NaN pixels); trapped
// (TrappedFp.Fuzz.*), 34 (a level beyond float), 42 (an opaque slice sampling an infinity), 150 (a
// volume's stops beyond float) 102796 (second differences of values near float's largest) and 103823 (the
// near-miss search's parabola over gaps near 1e36), 107192 (the survey's second differences reading
// a NaN in the neighbouring slab before that slab was checked), 113630 (the parabola's squared
// distances at spacing 1e19), 119052 (the quadratic hit correction's slope per world unit, values
// near 4e36 at spacing 1e-14) and 335 (pre-integration's running integrals over a value range beyond float).
TEST(Fuzz, FoundCasesThrowAVismoErrorOrReturnAnImageWithoutNaN) {
  const std::vector<vismo::Backend> backends = vismo::available_backends();
  double slowest = 0;
  for (const std::uint64_t found : {2277u, 100838u, 108082u, 34u, 42u, 150u, 102796u, 103823u, 107192u, 113630u, 119052u, 335u})
    check_case(found, backends, slowest);
}

}  // namespace
