// The synthetic-spheres dataset, views and analytic ground truth.
#include "spheres.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "vismo/error.hpp"

namespace vismo::spheres {

void validate(const Params& p) {
  if (p.P < 1) throw InvalidArgument("--P: need at least one subdomain, got " + std::to_string(p.P));
  if (p.n < 2) throw InvalidArgument("--n: need at least 2 points per axis, got " + std::to_string(p.n));
  if (p.n > 2048) throw InvalidArgument("--n: at most 2048 points per axis, got " + std::to_string(p.n));
  if (p.K < 1) throw InvalidArgument("--K: need at least one sphere per axis, got " + std::to_string(p.K));
  if (!(p.s > 0.0) || !std::isfinite(p.s)) throw InvalidArgument("--s: the radius factor must be positive");
}

std::vector<float> make_subdomain(const Params& p) {
  validate(p);
  const std::size_t n = static_cast<std::size_t>(p.n);
  std::vector<float> values(n * n * n);
  const double h = p.spacing(), rho = p.radius();
  const int K = p.K;
  // Per axis: the lattice-cell centre of each node coordinate.
  std::vector<double> coord(n), centre(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double q = static_cast<double>(i) * h;
    const int a = std::clamp(static_cast<int>(std::floor(q * K)), 0, K - 1);
    coord[i] = q;
    centre[i] = (a + 0.5) / K;
  }
  auto fill = [&](std::size_t k_begin, std::size_t k_end) {
    for (std::size_t k = k_begin; k < k_end; ++k) {
      const double dz = coord[k] - centre[k];
      for (std::size_t j = 0; j < n; ++j) {
        const double dy = coord[j] - centre[j];
        float* row = values.data() + n * (j + n * k);
        for (std::size_t i = 0; i < n; ++i) {
          const double dx = coord[i] - centre[i];
          row[i] = static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz) / rho);
        }
      }
    }
  };
  const std::size_t workers = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(fill, n * w / workers, n * (w + 1) / workers);
  for (auto& t : pool) t.join();
  return values;
}

FieldView<float> subdomain_view(const std::vector<float>& values, const Params& p, int r) {
  const double h = p.spacing();
  return FieldView<float>(values.data(), {p.n, p.n, p.n}, {static_cast<double>(r), 0.0, 0.0}, {h, h, h}, {},
                          "spheres[" + std::to_string(r) + "]");
}

namespace {

// Ghost layers of subdomain r along x: `ghost` towards a neighbour, none at
// the domain's faces (y and z have no neighbours).
GhostWidths disjoint_ghosts(const Params& p, int r, int ghost) {
  GhostWidths g;
  g.lo[0] = r > 0 ? ghost : 0;
  g.hi[0] = r < p.P - 1 ? ghost : 0;
  return g;
}

int owned_x(const Params& p, int r) { return r == p.P - 1 ? p.n : p.n - 1; }

}  // namespace

DisjointBlock make_disjoint_block(const Params& p, int r, int ghost) {
  validate(p);
  // A ghost layer deeper than a neighbour's owned nodes would need the
  // neighbour's neighbour: no code holds that, so neither does this one.
  if (ghost < 1 || ghost > p.n - 1)
    throw InvalidArgument("--ghost: disjoint ownership needs 1 to n - 1 = " + std::to_string(p.n - 1) +
                          " ghost layers, got " + std::to_string(ghost));
  DisjointBlock b;
  b.params = p;
  b.r = r;
  b.ghost = ghost;
  const GhostWidths g = disjoint_ghosts(p, r, ghost);
  const int n = p.n;
  const std::size_t ax = static_cast<std::size_t>(owned_x(p, r) + g.lo[0] + g.hi[0]);
  const std::size_t ayz = static_cast<std::size_t>(n);
  b.values.resize(ax * ayz * ayz);
  const double h = p.spacing(), rho = p.radius();
  const int K = p.K;
  // Offset from the lattice-cell centre of local node i, by make_subdomain()'s
  // arithmetic; a ghost node maps to its owner's local index (every
  // subdomain holds the same values), so ghosts are the neighbour's values.
  auto offsets = [&](std::size_t count, int lo) {
    std::vector<double> d(count);
    for (std::size_t a = 0; a < count; ++a) {
      int i = static_cast<int>(a) - lo;
      if (i < 0) i += n - 1;
      if (i > n - 1) i -= n - 1;
      const double q = static_cast<double>(i) * h;
      const int cell = std::clamp(static_cast<int>(std::floor(q * K)), 0, K - 1);
      d[a] = q - (cell + 0.5) / K;
    }
    return d;
  };
  const std::vector<double> dx = offsets(ax, g.lo[0]), dyz = offsets(ayz, 0);
  for (std::size_t k = 0; k < ayz; ++k)
    for (std::size_t j = 0; j < ayz; ++j) {
      float* row = b.values.data() + ax * (j + ayz * k);
      for (std::size_t i = 0; i < ax; ++i)
        row[i] = static_cast<float>(std::sqrt(dx[i] * dx[i] + dyz[j] * dyz[j] + dyz[k] * dyz[k]) / rho);
    }
  return b;
}

FieldView<float> DisjointBlock::view() const {
  const int n = params.n;
  const GhostWidths g = disjoint_ghosts(params, r, ghost);
  FieldLayout layout;
  layout.ghosts = g;
  layout.allocated = {owned_x(params, r) + g.lo[0] + g.hi[0], n, n};
  const std::int64_t global_x = static_cast<std::int64_t>(params.P) * (n - 1) + 1;
  layout.placement = GridPlacement{{static_cast<std::int64_t>(r) * (n - 1), 0, 0}, {global_x, n, n}, {false, false, false},
                                   Ownership::disjoint};
  const double h = params.spacing();
  return FieldView<float>(values.data(), {owned_x(params, r), n, n}, {static_cast<double>(r), 0.0, 0.0}, {h, h, h},
                          layout, "spheres[" + std::to_string(r) + "]");
}

Params with_size(int n, int K, double s) {
  Params p;
  p.n = n;
  p.K = K;
  p.s = s;
  return p;
}

std::vector<AnyField> subdomain_views(const std::vector<float>& values, const Params& p) {
  std::vector<AnyField> blocks;
  for (int r = 0; r < p.P; ++r) blocks.emplace_back(subdomain_view(values, p, r));
  return blocks;
}

Scene surface_scene(const Params& params, const std::string& view, int width, int height) {
  Scene scene;
  scene.isosurfaces.push_back(Isosurface{1.0});
  scene.width = width;
  scene.height = height;
  scene.camera = view_camera(view, params);
  return scene;
}

Camera view_camera(const std::string& view, const Params& p) {
  const Vec3d c{p.P / 2.0, 0.5, 0.5};
  const Vec3d up{0, 1, 0};
  if (view == "front") return Camera::perspective(c + Vec3d{0, 0, 2.4}, c, up, 30.0);
  if (view == "oblique") return Camera::perspective(c + normalize(Vec3d{0.6, 0.45, 0.66}) * 2.6, c, up, 30.0);
  if (view == "inside") return Camera::perspective({0.37, 0.41, 0.52}, c, up, 30.0);
  throw InvalidArgument("--view: unknown view '" + view + "' (expected front, oblique or inside)");
}

Hit first_hit(const Ray& ray, const Params& p) {
  Hit best;
  best.t = std::numeric_limits<double>::infinity();
  const double rho = p.radius();
  for (int r = 0; r < p.P; ++r)
    for (int a = 0; a < p.K; ++a)
      for (int b = 0; b < p.K; ++b)
        for (int c = 0; c < p.K; ++c) {
          const Vec3d centre{r + (a + 0.5) / p.K, (b + 0.5) / p.K, (c + 0.5) / p.K};
          const Vec3d oc = ray.origin - centre;
          const double half_b = dot(oc, ray.direction);
          const double disc = half_b * half_b - (dot(oc, oc) - rho * rho);
          if (disc < 0) continue;
          const double root = std::sqrt(disc);
          double t = -half_b - root;
          if (t < 0) t = -half_b + root;  // eye inside this sphere
          if (t < 0 || t >= best.t) continue;
          best.hit = true;
          best.t = t;
          best.normal = (ray.origin + ray.direction * t - centre) / rho;
        }
  return best;
}

namespace {

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

}  // namespace

Accuracy measure_accuracy(const Image& image, const Camera& camera, const Params& p, const Scene& scene) {
  if (!image.has_normals()) throw InvalidArgument("measure_accuracy: the image holds no normals");
  const Color surface = scene.isosurfaces.empty() ? Color{1.0f, 0.8f, 0.3f} : scene.isosurfaces.front().color;
  const Vec3d light = camera.forward();
  const double h = p.spacing();
  Accuracy acc;
  std::vector<double> depth_err, normal_err;
  double sq_err = 0;
  const int w = image.width(), hgt = image.height();
  for (int y = 0; y < hgt; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t px = image.index(x, y);
      const Ray ray = camera.ray(x + 0.5, y + 0.5, w, hgt);
      const Hit truth = first_hit(ray, p);
      const bool rendered_hit = std::isfinite(image.depth()[px]);
      double expected[3] = {scene.background.r, scene.background.g, scene.background.b};
      if (truth.hit) {
        ++acc.true_hit_pixels;
        const double shade = scene.lighting.ambient + scene.lighting.diffuse * std::fabs(dot(truth.normal, light));
        expected[0] = surface.r * shade;
        expected[1] = surface.g * shade;
        expected[2] = surface.b * shade;
      }
      if (truth.hit != rendered_hit) ++acc.mismatched_pixels;
      if (truth.hit && !rendered_hit) ++acc.missed_pixels;
      if (truth.hit && rendered_hit) {
        depth_err.push_back(std::fabs(image.depth()[px] - truth.t) / h);
        const Vec3d n{image.normals()[3 * px], image.normals()[3 * px + 1], image.normals()[3 * px + 2]};
        const double c = std::clamp(dot(normalize(n), truth.normal), -1.0, 1.0);
        normal_err.push_back(std::acos(c) * 180.0 / 3.14159265358979323846);
      }
      for (int ch = 0; ch < 3; ++ch) {
        const double d = std::clamp(static_cast<double>(image.rgba()[4 * px + ch]), 0.0, 1.0) - expected[ch];
        sq_err += d * d;
      }
    }
  acc.coverage_mismatch =
      acc.true_hit_pixels == 0 ? 0.0 : static_cast<double>(acc.mismatched_pixels) / acc.true_hit_pixels;
  acc.both_hit_pixels = static_cast<std::int64_t>(depth_err.size());
  acc.depth_rms_h = rms(depth_err);
  acc.normal_rms_deg = rms(normal_err);
  acc.depth_max_h = depth_err.empty() ? 0.0 : *std::max_element(depth_err.begin(), depth_err.end());
  acc.normal_max_deg = normal_err.empty() ? 0.0 : *std::max_element(normal_err.begin(), normal_err.end());
  acc.depth_p99_h = percentile(depth_err, 0.99);
  acc.normal_p99_deg = percentile(normal_err, 0.99);
  const double mse = sq_err / (3.0 * static_cast<double>(w) * hgt);
  acc.psnr_db = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return acc;
}

double field_at(const Vec3d& p, const Params& params) {
  const int r = std::clamp(static_cast<int>(std::floor(p.x)), 0, params.P - 1);
  const Vec3d q{p.x - r, p.y, p.z};
  double sq = 0;
  for (int a = 0; a < 3; ++a) {
    const int cell = std::clamp(static_cast<int>(std::floor(q[a] * params.K)), 0, params.K - 1);
    const double d = q[a] - (cell + 0.5) / params.K;
    sq += d * d;
  }
  return std::sqrt(sq) / params.radius();
}

SliceAccuracy measure_slice_accuracy(const Image& image, const Camera& camera, const Params& p, const Scene& scene) {
  if (scene.slices.empty() || !scene.slices.front().range)
    throw InvalidArgument("measure_slice_accuracy: the scene needs a slice with its range set");
  const Slice& slice = scene.slices.front();
  const Vec3d n = normalize(slice.plane.normal);
  const double span = slice.range->hi - slice.range->lo;
  SliceAccuracy acc;
  double sq_slice = 0, sq_all = 0;
  const int w = image.width(), hgt = image.height();
  for (int y = 0; y < hgt; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t px = image.index(x, y);
      const Ray ray = camera.ray(x + 0.5, y + 0.5, w, hgt);
      const double denom = dot(ray.direction, n);
      const double t = denom != 0.0 ? dot(slice.plane.point - ray.origin, n) / denom : -1.0;
      const Vec3d q = ray.origin + ray.direction * t;
      const bool inside = t > 0.0 && q.x >= 0 && q.x <= p.P && q.y >= 0 && q.y <= 1 && q.z >= 0 && q.z <= 1;
      Color want = scene.background;
      if (inside) {
        ++acc.slice_pixels;
        const double v = field_at(q, p);
        want = slice.colormap.at(span > 0 ? (v - slice.range->lo) / span : (v > slice.range->lo ? 1.0 : 0.0));
      }
      const bool shown = std::isfinite(image.depth()[px]);
      if (shown != inside) ++acc.mismatched_pixels;
      const float* got = image.rgba() + 4 * px;
      const double err[3] = {got[0] - want.r, got[1] - want.g, got[2] - want.b};
      for (double e : err) {
        sq_all += e * e;
        if (inside && shown) {
          sq_slice += e * e;
          acc.max_error_levels = std::max(acc.max_error_levels, 255.0 * std::fabs(e));
        }
      }
    }
  const double shown_both = static_cast<double>(acc.slice_pixels - acc.mismatched_pixels);
  acc.rms_error_levels = shown_both > 0 ? 255.0 * std::sqrt(sq_slice / (3.0 * shown_both)) : 0.0;
  const double mse = sq_all / (3.0 * static_cast<double>(w) * hgt);
  acc.psnr_db = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return acc;
}

}  // namespace vismo::spheres
