// HitArithmetic::float64 (hit_polish.hpp): each pixel's ray is rebuilt in
// double from the camera, the float hit on it is bracketed, and the
// crossing, its normal and its shading are computed again in double: the
// kernel's interpolants and headlight (kernels/isosurface.hpp,
// hit_resolution.hpp), the normal taken at the solved hit.
#include "hit_polish.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "double_interpolant.hpp"
#include "require.hpp"
#include "thread_count.hpp"
#include "vismo/error.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {
namespace {

// A float hit lies within float rounding of its crossing (a few 1e-5
// voxel), or of the one Newton step the kernel's correction takes (up to
// a few 1e-3): the first bracket tried is 1/32 voxel either side of it.
// Failing that (a field quantized by float, a graze, a kink), the ray is
// sampled in steps of 1/8 voxel (finer than anything the float march
// resolves at its 1-voxel step) from 2 voxels in front of the float hit to
// 2 behind: where the float field is quantized to ~0.8 voxel the float hit
// lies within about a voxel of the double crossing, and the kernel's
// correction moves a hit at most 1 voxel along the ray.
constexpr double kNearVoxels = 1.0 / 32;
constexpr double kSearchStepVoxels = 0.125;
constexpr double kSearchReachVoxels = 2.0;
// The kernel takes a correction only for a move of at most 1/8 voxel along
// the normal (quadratic_hit_offsets).
constexpr double kCorrectionNormalVoxels = 0.125;
// Crossings are solved to 1e-10 voxel: five orders of magnitude below what
// the float depth that stores them resolves (a relative 6e-8 of the depth),
// and reached in about five Illinois iterations from a 1/16-voxel bracket;
// the cap only guards against a pathological field.
constexpr double kResolutionVoxels = 1e-10;
constexpr int kMaxIterations = 100;

// What the pass needs of the scene, in double.
struct Surfaces {
  std::vector<double> level;
  std::vector<Color> color;
  double ambient = 0, diffuse = 0;
  Vec3d light;  // the headlight's direction: the view axis
  NormalMode normals = NormalMode::central;
  bool corrected = false;
};

// A sign change of field - level[surface] between s0 < s1 (t along the ray
// relative to the float hit); s0 == s1 when a sample hit the level exactly.
struct Bracket {
  int surface = 0;
  double s0 = 0, g0 = 0, s1 = 0, g1 = 0;
};

// A sign change of field - level between two samples, neither at the level.
std::optional<Bracket> sign_change(const std::vector<double>& level, double s0, double f0, double s1,
                                   double f1) {
  for (int k = 0; k < static_cast<int>(level.size()); ++k) {
    const double g0 = f0 - level[static_cast<std::size_t>(k)], g1 = f1 - level[static_cast<std::size_t>(k)];
    if (g0 != 0.0 && g1 != 0.0 && (g0 < 0.0) != (g1 < 0.0)) return Bracket{k, s0, g0, s1, g1};
  }
  return std::nullopt;
}

// A crossing of any level around `centre` along the ray, inside [lo, hi]:
// the one within `near` of it if the samples there bracket one, else the
// first in `reach` either way, sampled in steps of `step`. The first, not
// the nearest: where a grazing ray enters and leaves a surface within the
// window, its hit is the entry.
template <class Field>
std::optional<Bracket> crossing_around(Field&& field, const std::vector<double>& level, double centre,
                                       double lo, double hi, double near, double step, double reach) {
  const auto at_level = [&](double s, double f) -> std::optional<Bracket> {
    for (int k = 0; k < static_cast<int>(level.size()); ++k)
      if (f == level[static_cast<std::size_t>(k)]) return Bracket{k, s, 0.0, s, 0.0};
    return std::nullopt;
  };
  const double near_lo = std::max(lo, centre - near), near_hi = std::min(hi, centre + near);
  if (near_lo <= near_hi) {
    const double f_near_lo = field(near_lo), f_near_hi = field(near_hi);
    if (const auto b = at_level(near_lo, f_near_lo)) return b;
    if (const auto b = sign_change(level, near_lo, f_near_lo, near_hi, f_near_hi)) return b;
    if (const auto b = at_level(near_hi, f_near_hi)) return b;
  }
  const double from = std::max(lo, centre - reach), to = std::min(hi, centre + reach);
  double s0 = from, f0 = field(from);
  for (int i = 1;; ++i) {
    if (const auto b = at_level(s0, f0)) return b;
    if (!(s0 < to)) return std::nullopt;
    const double s1 = std::min(from + i * step, to), f1 = field(s1);
    if (const auto b = sign_change(level, s0, f0, s1, f1)) return b;
    s0 = s1;
    f0 = f1;
  }
}

// The crossing inside a bracket, to within `resolution`: Illinois regula
// falsi (as HitRefinement::illinois), run until the bracket is that narrow
// or stops shrinking.
template <class Field>
double solve_crossing(Field&& field, double level, Bracket b, double resolution) {
  if (b.s0 == b.s1) return b.s0;
  int kept_side = 0;
  for (int it = 0; it < kMaxIterations && b.s1 - b.s0 > resolution; ++it) {
    const double s = b.s0 + (b.s1 - b.s0) * (b.g0 / (b.g0 - b.g1));
    if (!(s > b.s0 && s < b.s1)) break;
    const double g = field(s) - level;
    if (g == 0.0) return s;
    if ((g < 0.0) == (b.g0 < 0.0)) {
      b.s0 = s;
      b.g0 = g;
      if (kept_side == 1) b.g1 *= 0.5;
      kept_side = 1;
    } else {
      b.s1 = s;
      b.g1 = g;
      if (kept_side == -1) b.g0 *= 0.5;
      kept_side = -1;
    }
  }
  const double s = b.s0 + (b.s1 - b.s0) * (b.g0 / (b.g0 - b.g1));
  return std::min(std::max(s, b.s0), b.s1);
}

// One block in double: its box, index-space transform and interpolant.
template <class T>
struct PolishBlock {
  Box3 box;
  Vec3d origin, inv_spacing;
  DoubleInterpolant<T> field;
};
using AnyPolishBlock = std::variant<PolishBlock<float>, PolishBlock<double>>;

struct PixelHit {
  double s;  // t relative to the float hit
  int surface;
  Vec3d normal;   // world, unit
  Vec3d central;  // the interpolant's central differences there (index space)
};

// The world unit normal at index-space p, as gradient_normal computes it
// (a zero or non-finite gradient faces the light); `central` holds p's
// central differences.
template <class T>
Vec3d normal_at(PolishBlock<T>& block, const Surfaces& surfaces, const Vec3d& p, double level,
                const Vec3d& central) {
  const Vec3d facing_light = -surfaces.light;
  if (surfaces.normals == NormalMode::none) return facing_light;
  Vec3d gradient = central;
  if (surfaces.normals == NormalMode::forward) {
    for (int a = 0; a < 3; ++a) {
      Vec3d ahead = p;
      ahead[a] += 1.0;
      gradient[a] = block.field.value(ahead) - level;
    }
  }
  gradient = mul(gradient, block.inv_spacing);
  const double len = length(gradient);
  if (!(len > 0.0) || !std::isfinite(len)) return facing_light;
  return gradient / len;
}

// The pixel's first hit near the float hit `base` (index space) along the
// index-space direction d (per unit t), within [lo, hi] of t relative to
// it, with its normal taken where it lies. Without the correction: the
// trilinear crossing. With it, the float hit lies on the corrected
// interpolant's crossing (moved there from the trilinear one by a Newton
// step, or found there by the near-miss check of a grazing ray): that
// crossing, unless the correction there is too large to trust. Nothing
// when no crossing is bracketed.
template <class T>
std::optional<PixelHit> solve_pixel(PolishBlock<T>& block, const Surfaces& surfaces, const Vec3d& base,
                                    const Vec3d& d, double lo, double hi) {
  const double t_per_voxel = 1.0 / length(d);
  if (!std::isfinite(t_per_voxel)) return std::nullopt;
  const double resolution = kResolutionVoxels * t_per_voxel;
  const auto point = [&](double s) { return base + d * s; };
  const auto trilinear = [&](double s) { return block.field.value(point(s)); };
  const auto corrected = [&](double s) { return block.field.corrected(point(s)); };
  const auto crossing = [&](const auto& field, double reach_voxels) {
    return crossing_around(field, surfaces.level, 0.0, lo, hi, kNearVoxels * t_per_voxel,
                           kSearchStepVoxels * t_per_voxel, reach_voxels * t_per_voxel);
  };
  const auto solved = [&](const auto& field) -> std::optional<PixelHit> {
    const auto b = crossing(field, kSearchReachVoxels);
    if (!b) return std::nullopt;
    const double level = surfaces.level[static_cast<std::size_t>(b->surface)];
    const double s = solve_crossing(field, level, *b, resolution);
    const Vec3d p = point(s), central = block.field.central_differences(p);
    return PixelHit{s, b->surface, normal_at(block, surfaces, p, level, central), central};
  };
  if (!surfaces.corrected) return solved(trilinear);
  const std::optional<PixelHit> hit = solved(corrected);
  if (!hit) return solved(trilinear);
  // How far the correction moved the surface, along its normal: C over the
  // gradient. Beyond 1/8 voxel the field has a kink or a jump, where the
  // quadratic model does not hold and the kernel keeps the trilinear hit.
  // (The kernel also refuses moves over a voxel along the ray, which its
  // single Newton step cannot make reliably on grazing rays; the solve
  // here converges on them.)
  const double correction =
      surfaces.level[static_cast<std::size_t>(hit->surface)] - block.field.value(point(hit->s));
  if (std::fabs(correction) <= kCorrectionNormalVoxels * 0.5 * length(hit->central)) return hit;
  const std::optional<PixelHit> kept = solved(trilinear);
  return kept ? kept : hit;
}

// The crossing of the block that found the float hit at `depth`, searched
// along the ray's span inside the block (the kernel keeps hits there:
// blocks are composited in visibility order).
template <class T>
std::optional<PixelHit> solve_in_block(PolishBlock<T>& block, const Surfaces& surfaces, const Ray& ray,
                                       double depth) {
  double t_enter = 0.0, t_exit = 0.0;
  if (!intersect_box(ray, block.box, t_enter, t_exit)) return std::nullopt;
  const Vec3d base = mul(ray.origin + ray.direction * depth - block.origin, block.inv_spacing);
  const Vec3d d = mul(ray.direction, block.inv_spacing);
  return solve_pixel(block, surfaces, base, d, t_enter - depth, t_exit - depth);
}

Surfaces surfaces_of(const Scene& scene, const Camera& camera) {
  Surfaces s;
  for (const Isosurface& iso : scene.isosurfaces) {
    s.level.push_back(iso.level);
    s.color.push_back(iso.color);
  }
  s.ambient = scene.lighting.ambient;
  s.diffuse = scene.lighting.diffuse;
  s.light = camera.forward();
  s.normals = scene.options.normals;
  s.corrected = scene.options.hit_correction == HitCorrection::quadratic;
  return s;
}

// Where a block's crossings are searched: its box, and for a placed
// block (whose lattice march keeps the hits its half-open region holds,
// global_frame.hpp, whose crossing may lie just across its face) a voxel
// beyond each face its ghost layers cover, within the global domain.
template <class T>
Box3 polish_box(const FieldView<T>& view) {
  Box3 box = view.bounds();
  if (!view.placement()) return box;
  const GridPlacement& p = *view.placement();
  for (int a = 0; a < 3; ++a) {
    const double h = view.spacing()[a];
    const double lo = view.origin()[a] - static_cast<double>(p.offset[a]) * h;
    const double hi = lo + static_cast<double>(p.global[a] - 1 + (p.periodic[a] ? 1 : 0)) * h;
    if (view.ghost_below(a) > 0) box.lo[a] = std::max(lo, box.lo[a] - h);
    if (view.ghost_above(a) > 0) box.hi[a] = std::min(hi, box.hi[a] + h);
  }
  return box;
}

AnyPolishBlock polish_block(const AnyField& any) {
  return std::visit(
      [](const auto& view) -> AnyPolishBlock {
        using T = typename std::decay_t<decltype(view)>::value_type;
        const Vec3d h = view.spacing();
        return PolishBlock<T>{
            polish_box(view), view.origin(), {1.0 / h.x, 1.0 / h.y, 1.0 / h.z}, DoubleInterpolant<T>(view)};
      },
      any);
}

}  // namespace

FirstHitPolish::FirstHitPolish(const std::vector<AnyField>& blocks, const Scene& scene, const Camera& camera,
                               const float* clip_depth, Image& image, const FrameBand& band, int threads)
    : blocks_(blocks),
      scene_(scene),
      camera_(camera),
      clip_depth_(clip_depth),
      image_(image),
      band_(band),
      threads_(threads) {
  if (scene.options.hit_arithmetic == HitArithmetic::float64 && !scene.isosurfaces.empty())
    handled_.assign(image.pixel_count(), 0);
}

void FirstHitPolish::after_block(std::size_t block, PixelRect footprint) {
  if (handled_.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const Surfaces surfaces = surfaces_of(scene_, camera_);
  const int width = band_.width, height = band_.height;
  float* rgba = image_.rgba();
  float* depth = image_.depth();
  float* normals = image_.has_normals() ? image_.normals() : nullptr;
  const std::size_t rows = static_cast<std::size_t>(footprint.y1 - footprint.y0);
  // Bands of rows, each with its own copy of the block (its cell cache).
  run_in_bands(threads_, rows, 4, [&](std::size_t row_begin, std::size_t row_end) {
    AnyPolishBlock local = polish_block(blocks_[block]);
    for (std::size_t r = row_begin; r < row_end; ++r)
      for (int x = footprint.x0; x < footprint.x1; ++x) {
        const int y = footprint.y0 + static_cast<int>(r);
        const std::size_t p = image_.index(x, y - band_.y0);
        // Pixels this block gave their first hit: a depth now, none before.
        if (handled_[p] != 0 || !std::isfinite(depth[p])) continue;
        handled_[p] = 1;
        // Opaque surfaces only (validate_frame): a hit pixel is opaque.
        if (rgba[4 * p + 3] != 1.0f) continue;
        const Ray ray = camera_.ray(x + 0.5, y + 0.5, width, height);
        const auto hit =
            std::visit([&](auto& b) { return solve_in_block(b, surfaces, ray, depth[p]); }, local);
        if (!hit) continue;
        const float solved_depth = static_cast<float>(depth[p] + hit->s);
        // An opaque slice in front of the re-solved hit: the march stopped at the slice, keep its hit.
        if (clip_depth_ != nullptr && solved_depth > clip_depth_[p]) continue;
        const Color& color = surfaces.color[static_cast<std::size_t>(hit->surface)];
        const double shade =
            surfaces.ambient + surfaces.diffuse * std::fabs(dot(hit->normal, surfaces.light));
        rgba[4 * p] = static_cast<float>(color.r * shade);
        rgba[4 * p + 1] = static_cast<float>(color.g * shade);
        rgba[4 * p + 2] = static_cast<float>(color.b * shade);
        depth[p] = solved_depth;
        if (normals != nullptr)
          for (int a = 0; a < 3; ++a)
            normals[3 * p + static_cast<std::size_t>(a)] = static_cast<float>(hit->normal[a]);
      }
  });
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vismo::detail
