// The synthetic-spheres benchmark dataset of the paper's section 3 (exactly
// as ../shared/specs/synthetic-spheres.md defines it), its views, and the
// analytic ground truth that renders are measured against.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/field.hpp"
#include "vismo/image.hpp"
#include "vismo/scene.hpp"

namespace vismo::spheres {

inline constexpr double kReferenceRadius = 0.4;  // R

struct Params {
  int P = 2;       ///< subdomains along x, subdomain r covers [r, r+1] x [0,1]^2
  int n = 240;     ///< nodes per axis per subdomain
  int K = 1;       ///< spheres per axis per subdomain
  double s = 1.0;  ///< radius factor: rho = s * R / K

  double spacing() const { return 1.0 / (n - 1); }
  double radius() const { return s * kReferenceRadius / K; }
  int sphere_count() const { return P * K * K * K; }
};

/// Throws InvalidArgument naming the flag for P < 1, n < 2, K < 1, s <= 0.
void validate(const Params& params);

/// The n^3 float values of one subdomain (identical for every r), x fastest.
std::vector<float> make_subdomain(const Params& params);

/// The view of subdomain r's values, at origin (r, 0, 0) with spacing h.
FieldView<float> subdomain_view(const std::vector<float>& values, const Params& params, int r);

/// The views of all P subdomains (the blocks of one process rendering the
/// whole dataset), in order r = 0..P-1.
std::vector<AnyField> subdomain_views(const std::vector<float>& values, const Params& params);

/// Subdomain r held as finite-difference codes hold it (`--ownership
/// disjoint`): r owns the global nodes r * (n - 1) onwards, n - 1 of them
/// (n for the last subdomain, which ends at the domain's last node), and
/// keeps `ghost` layers towards each neighbour along x, holding exactly the
/// neighbour's values. The domain's outer faces keep none: the shared layout
/// has none there either, so both layouts read the same nodes at the domain
/// boundary and differ only at the rank faces. Owned values are bitwise
/// those of make_subdomain().
struct DisjointBlock {
  std::vector<float> values;  ///< the allocated nodes, ghosts included, x fastest
  FieldView<float> view() const;
  Params params;
  int r = 0;
  int ghost = 1;
};

/// Throws InvalidArgument naming --ghost for ghost < 1 or ghost > n - 1.
DisjointBlock make_disjoint_block(const Params& params, int r, int ghost);

/// Params with n, K and s set and the others at their defaults.
Params with_size(int n, int K, double s);

/// A dataset ready to render: the values of `params` and the views of its
/// P blocks into them. Not copyable (the views point into `values`).
struct Dataset {
  explicit Dataset(const Params& p)
      : params(p), values(make_subdomain(p)), blocks(subdomain_views(values, p)) {}
  Dataset(const Dataset&) = delete;
  Dataset& operator=(const Dataset&) = delete;
  Params params;
  std::vector<float> values;
  std::vector<AnyField> blocks;
};

/// The paper's views: "front", "oblique", "inside" (spec: Views).
Camera view_camera(const std::string& view, const Params& params);

/// The spec's scene: the sphere surfaces (level 1) seen from `view` at
/// width x height, default render options.
Scene surface_scene(const Params& params, const std::string& view, int width, int height);

/// The exact first hit of a ray with the union of all spheres.
struct Hit {
  bool hit = false;
  double t = 0;
  Vec3d normal{};
};
Hit first_hit(const Ray& ray, const Params& params);

/// Errors of a render against the analytic truth (spec: Ground truth).
struct Accuracy {
  std::int64_t true_hit_pixels = 0;
  std::int64_t mismatched_pixels = 0;  ///< hit/miss disagrees
  std::int64_t missed_pixels = 0;      ///< of those, truly hit but rendered empty
  double coverage_mismatch = 0;        ///< mismatched / true hit pixels
  std::int64_t both_hit_pixels = 0;
  double depth_rms_h = 0, depth_p99_h = 0, depth_max_h = 0;  ///< |t - t_true| / h
  double normal_rms_deg = 0, normal_p99_deg = 0, normal_max_deg = 0;
  double psnr_db = 0;  ///< shaded image against the shaded truth, float RGB in [0, 1]
};

/// `image` must hold first-hit normals (RenderOptions::store_normals).
Accuracy measure_accuracy(const Image& image, const Camera& camera, const Params& params, const Scene& scene);

/// The sphere field f at world point p (spec: The field), in double.
double field_at(const Vec3d& p, const Params& params);

/// Errors of an opaque slice against the colormap of the analytic field at
/// each pixel's analytic ray-plane point (inside [0, P] x [0, 1]^2).
struct SliceAccuracy {
  std::int64_t slice_pixels = 0;       ///< pixels whose ray meets the slice inside the domain
  std::int64_t mismatched_pixels = 0;  ///< slice shown or not where the truth disagrees
  double max_error_levels = 0;         ///< largest |colour - truth| over channels, in 1/255
  double rms_error_levels = 0;
  double psnr_db = 0;                  ///< over the whole image, float RGB in [0, 1]
};

/// `image` is the flattened render of `scene`, whose first slice has its
/// range set; pixels without slice must show the background.
SliceAccuracy measure_slice_accuracy(const Image& image, const Camera& camera, const Params& params,
                                     const Scene& scene);

}  // namespace vismo::spheres
