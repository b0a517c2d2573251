// Opaque slices: validation, value ranges, ray-plane set-up per pixel, the
// owner block's samples through the backend, and the colormap.
#include "slice_pass.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "require.hpp"
#include "thread_count.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/float_bits.hpp"
#include "vismo/error.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/detail/slice_rows.hpp"

namespace vismo::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string slice_key(std::size_t k) { return "scene.slices[" + std::to_string(k) + "]"; }

// Colormap::at in constant time: each of kBins equal bins of [0, 1] knows
// the last stop at or below its start, so a lookup passes at most the stops
// that fall inside one bin. The interpolation is Colormap::at's.
class ColormapLookup {
 public:
  explicit ColormapLookup(const Colormap& map) : stops_(map.stops()), first_(kBins + 1) {
    std::size_t k = 0;
    for (std::size_t bin = 0; bin <= kBins; ++bin) {
      const double start = static_cast<double>(bin) / kBins;
      while (k + 1 < stops_.size() && stops_[k + 1].position <= start) ++k;
      first_[bin] = k;
    }
  }

  Color at(double u) const {
    if (!std::isgreater(u, 0.0)) u = 0.0;  // NaN too (a quiet compare), as Colormap::at
    if (u > 1.0) u = 1.0;
    if (u <= stops_.front().position) return stops_.front().color;
    if (u >= stops_.back().position) return stops_.back().color;
    // u * kBins is exact (a power of two), so the bin starts at or below u.
    std::size_t k = first_[static_cast<std::size_t>(u * kBins)];
    while (stops_[k + 1].position <= u) ++k;  // ends before the last stop: u is below it
    const ColorStop& a = stops_[k];
    const ColorStop& b = stops_[k + 1];
    const float w = static_cast<float>((u - a.position) / (b.position - a.position));
    return Color{a.color.r + w * (b.color.r - a.color.r), a.color.g + w * (b.color.g - a.color.g),
                 a.color.b + w * (b.color.b - a.color.b)};
  }

 private:
  static constexpr std::size_t kBins = 1024;
  std::vector<ColorStop> stops_;
  std::vector<std::size_t> first_;
};

// Where a field value lands on its slice's colormap.
struct SliceColoring {
  ColormapLookup lookup;
  double lo, inv_span;
  bool step;  // lo == hi: values at or below lo map to 0, above to 1

  Color at(float value) const {
    const double v = value;
    return lookup.at(step ? (v > lo ? 1.0 : 0.0) : (v - lo) * inv_span);
  }
};

// A slice plane in set-up form (SlicePlane).
SlicePlane slice_plane(const Plane& plane) {
  SlicePlane s;
  s.point = plane.point;
  // Scaled by the largest component first: the length can then neither
  // overflow nor underflow.
  const double m = std::max({std::fabs(plane.normal.x), std::fabs(plane.normal.y), std::fabs(plane.normal.z)});
  const Vec3d n = plane.normal / m;
  s.normal = n / length(n);
  int nonzero = 0;
  for (int a = 0; a < 3; ++a)
    if (n[a] != 0.0) {
      ++nonzero;
      s.axis = a;
    }
  if (nonzero != 1) s.axis = -1;
  return s;
}

template <class T>
ValueRange view_extrema(const FieldView<T>& v, int threads) {
  const Dims3 d = v.dims();
  const Strides3 s = v.strides();
  std::vector<ValueRange> partial(static_cast<std::size_t>(threads), ValueRange{kInf, -kInf});
  std::vector<std::uint8_t> non_finite(static_cast<std::size_t>(threads), 0);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    // kWays independent accumulators: without -ffast-math the compiler may
    // not reorder one running min, max or sum, but it vectorises these.
    constexpr int kWays = 16;
    T lo[kWays], hi[kWays], poison[kWays];
    for (int w = 0; w < kWays; ++w) {
      lo[w] = std::numeric_limits<T>::infinity();
      hi[w] = -lo[w];
      poison[w] = 0;
    }
    // A NaN or an infinity is folded as 0 and counted apart, tested on its
    // bits: compared, it would raise FE_INVALID in a host that traps it.
    const auto fold = [&](int w, T x) {
      const bool finite = finite_bits(x);
      const T safe = finite ? x : T(0);
      lo[w] = std::min(lo[w], safe);
      hi[w] = std::max(hi[w], safe);
      poison[w] += finite ? T(0) : T(1);
    };
    for (std::int64_t k = next_plane++; k < d.z; k = next_plane++)
      for (std::int64_t j = 0; j < d.y; ++j) {
        const T* row = v.first_node() + v.offset(0, j, k);
        std::int64_t i = 0;
        for (; s.x == 1 && i + kWays <= d.x; i += kWays)
          for (int w = 0; w < kWays; ++w) fold(w, row[i + w]);
        for (; i < d.x; ++i) fold(0, row[i * s.x]);
      }
    ValueRange mine{kInf, -kInf};
    bool bad = false;
    for (int w = 0; w < kWays; ++w) {
      mine.lo = std::min(mine.lo, static_cast<double>(lo[w]));
      mine.hi = std::max(mine.hi, static_cast<double>(hi[w]));
      bad = bad || poison[w] != T(0);
    }
    partial[static_cast<std::size_t>(t)] = mine;
    non_finite[static_cast<std::size_t>(t)] = bad ? 1 : 0;
  });
  ValueRange out{kInf, -kInf};
  bool bad = false;
  for (std::size_t t = 0; t < partial.size(); ++t) {
    out.lo = std::min(out.lo, partial[t].lo);
    out.hi = std::max(out.hi, partial[t].hi);
    bad = bad || non_finite[t] != 0;
  }
  if (bad)  // name the first bad node, whichever thread met it
    for (std::int64_t k = 0; k < d.z; ++k)
      for (std::int64_t j = 0; j < d.y; ++j)
        for (std::int64_t i = 0; i < d.x; ++i)
          if (!std::isfinite(static_cast<double>(v(i, j, k)))) throw_non_finite_node(v, i, j, k);
  return out;
}

using AnyGridAccess = std::variant<GridAccess<float>, GridAccess<double>>;

// Points of one band of rows that one block's copy of one slice's field
// colours, padded for the sampling kernel.
struct PointList {
  std::vector<std::int32_t> pixel;
  std::vector<float> depth, x, y, z, value;
  std::size_t count = 0;

  void reserve(std::size_t n) {
    for (auto* v : {&depth, &x, &y, &z, &value}) v->resize(n + kMaxSimdLanes);
    pixel.resize(n + kMaxSimdLanes);
  }
  void push(std::int32_t p, float t, Vec3f q) {
    pixel[count] = p;
    depth[count] = t;
    x[count] = q.x;
    y[count] = q.y;
    z[count] = q.z;
    ++count;
  }
  std::size_t padded() {
    const std::size_t n = (count + kMaxSimdLanes - 1) / kMaxSimdLanes * kMaxSimdLanes;
    std::fill(x.begin() + static_cast<std::ptrdiff_t>(count), x.begin() + static_cast<std::ptrdiff_t>(n), 0.0f);
    std::fill(y.begin() + static_cast<std::ptrdiff_t>(count), y.begin() + static_cast<std::ptrdiff_t>(n), 0.0f);
    std::fill(z.begin() + static_cast<std::ptrdiff_t>(count), z.begin() + static_cast<std::ptrdiff_t>(n), 0.0f);
    return n;
  }
};

// Rows per unit of work: a band of 2048 x 8 pixels keeps its point lists in
// cache and gives 128 bands to share out for a 1024-row image.
constexpr int kBandRows = 8;

// No point list (of those a band fills).
constexpr std::size_t kNoList = std::numeric_limits<std::size_t>::max();

}  // namespace

SliceDomain local_slice_domain(const std::vector<FieldSet>& blocks) {
  SliceDomain d;
  for (const FieldSet& set : blocks) d.boxes.push_back(field_bounds(set.front()));
  return d;
}

std::vector<ValueRange> slice_field_extrema(const Scene& scene, const std::vector<FieldSet>& blocks, int threads) {
  std::vector<ValueRange> out;
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    if (s.range) {
      out.push_back(*s.range);
      continue;
    }
    ValueRange r{kInf, -kInf};
    for (const FieldSet& set : blocks) {
      const ValueRange b =
          std::visit([&](const auto& v) { return view_extrema(v, threads); }, select_field(set, s.field, slice_key(k)));
      r.lo = std::min(r.lo, b.lo);
      r.hi = std::max(r.hi, b.hi);
    }
    out.push_back(r);
  }
  return out;
}

Scene with_slice_ranges(const Scene& scene, const std::vector<ValueRange>& extrema) {
  Scene out = scene;
  for (std::size_t k = 0; k < out.slices.size(); ++k) {
    Slice& s = out.slices[k];
    if (s.range) continue;
    const ValueRange r = extrema.at(k);
    require(r.lo <= r.hi, slice_key(k) + ".range: the field has no values to take the range of");
    s.range = r;
  }
  return out;
}

namespace {

// The opaque slices of a scene in set-up form, in scene order.
struct OpaqueSet {
  std::vector<std::size_t> index;  // in scene.slices
  std::vector<SlicePlane> planes;
  std::vector<SliceColoring> colorings;
};

OpaqueSet opaque_set(const Scene& scene) {
  OpaqueSet set;
  // Only opaque slices: translucent ones are met while marching.
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    if (s.opacity != 1.0f) continue;
    require(s.range.has_value(), slice_key(k) + ".range: unresolved (with_slice_ranges first)");
    set.index.push_back(k);
    set.planes.push_back(slice_plane(s.plane));
    const double span = s.range->hi - s.range->lo;
    set.colorings.push_back(SliceColoring{ColormapLookup(s.colormap), s.range->lo, span > 0.0 ? 1.0 / span : 0.0,
                                          !(span > 0.0)});
  }
  return set;
}

// Per local block: where its index space sits, and each opaque slice's
// field in it (grids[block * slices + slice]).
struct LocalFields {
  struct Frame {
    Vec3d origin, inv_spacing;
  };
  std::vector<Frame> frames;
  std::vector<AnyGridAccess> grids;
};

LocalFields local_fields(const Scene& scene, const std::vector<FieldSet>& blocks, const OpaqueSet& opaque) {
  LocalFields out;
  for (const FieldSet& set : blocks) {
    std::visit(
        [&](const auto& v) {
          out.frames.push_back({v.origin(), Vec3d{1.0 / v.spacing().x, 1.0 / v.spacing().y, 1.0 / v.spacing().z}});
        },
        set.front());
    for (std::size_t k : opaque.index)
      std::visit([&](const auto& v) { out.grids.emplace_back(make_grid_access(v)); },
                 select_field(set, scene.slices[k].field, slice_key(k)));
  }
  return out;
}

// What listing a band's slice points reads.
struct BandSetup {
  const SliceRowScene& rows;
  SliceRowSetup setup;
  const SliceDomain& domain;
  const std::vector<LocalFields::Frame>& frames;
  std::size_t local_count;
};

// Every pixel of rows [y0, y1) of `frame_band`: its nearest slice point
// (its depth into `clip`, when given) and, when a local block owns it, the
// point in that block's index space on the list of its block and slice.
// Pixels are numbered in the band's layer; `row` is room for one row.
void list_band_points(const BandSetup& b, const FrameBand& frame_band, int y0, int y1, SliceRowPoints& row,
                      std::vector<PointList>& lists, float* clip) {
  const int width = b.rows.width;
  for (int y = y0; y < y1; ++y) {
    b.setup(b.rows, y, row);
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(x);
      const std::size_t p = static_cast<std::size_t>(y - frame_band.y0) * static_cast<std::size_t>(width) + i;
      const double t = row.t[i];
      if (clip != nullptr) clip[p] = static_cast<float>(t);
      if (t == kInf) continue;
      const std::size_t box = static_cast<std::size_t>(row.box[i]);
      if (box < b.domain.first_local || box >= b.domain.first_local + b.local_count) continue;
      const std::size_t block = box - b.domain.first_local;
      // Index space of the owner, from the double point: the same
      // precision rule as the ray queue.
      const Vec3d point{row.x[i], row.y[i], row.z[i]};
      const Vec3f q = vec_cast<float>(mul(point - b.frames[block].origin, b.frames[block].inv_spacing));
      lists[block * b.rows.plane_count + static_cast<std::size_t>(row.slice[i])].push(static_cast<std::int32_t>(p),
                                                                                       static_cast<float>(t), q);
    }
  }
}

// The magnitude a cell's values may reach for the slice kernels to take
// them: for a cell's corners, all within it is extrapolates_in_float of
// their range, the survey's rule (the bound leaves every width the kernels
// form inside float).
static_assert(6.0 * kLargestNodeMagnitude <= std::numeric_limits<float>::max());
constexpr float kLargestSliceNode = static_cast<float>(kLargestNodeMagnitude);

// Whether the cell the kernel interpolates at index-space (x, y, z)
// (kernels/trilinear.hpp: floor(x) clamped to the grid's cells) of a double
// grid holds values whose floats lie within kLargestSliceNode, tested on
// the bits (raising nothing). Checked before the backend converts them to
// float: an overflowing conversion, inf - inf or an overflowing difference
// would raise FE_OVERFLOW or FE_INVALID in a host that traps them. (Float
// grids are checked by the backend's sample as it reads them.)
bool cell_interpolates(const GridAccess<double>& g, float x, float y, float z) {
  const float q[3] = {x, y, z};
  const std::int64_t stride[3] = {g.sx, g.sy, g.sz};
  std::int64_t index = 0;
  for (int a = 0; a < 3; ++a)
    index += static_cast<std::int64_t>(std::min(std::max(std::floor(q[a]), g.cell_lo[a]), g.cell_hi[a])) * stride[a];
  bool all = true;
  for (const double* corner : g.corner) {
    const double v = corner[index];
    all &= holds_in_float(v) && within_magnitude_bits(static_cast<float>(v), kLargestSliceNode);
  }
  return all;
}

// A point list's field values through the backend (padding included).
// Returns false, the values then meaningless, when a cell they read holds
// a value float arithmetic cannot take.
bool sample_list(const BackendOps& backend, const AnyGridAccess& grid, PointList& l) {
  const std::size_t n = l.padded();
  if (const auto* g = std::get_if<GridAccess<float>>(&grid))
    return backend.sample_points_float(*g, l.x.data(), l.y.data(), l.z.data(), n, kLargestSliceNode, l.value.data());
  const GridAccess<double>& g = std::get<GridAccess<double>>(grid);
  for (std::size_t i = 0; i < n; ++i)
    if (!cell_interpolates(g, l.x[i], l.y[i], l.z[i])) return false;
  backend.sample_points_double(g, l.x.data(), l.y.data(), l.z.data(), n, l.value.data());
  return true;
}

}  // namespace

OpaqueSlices::OpaqueSlices(const Scene& scene, const Camera& camera, const std::vector<FieldSet>& blocks,
                           const SliceDomain& domain, const BackendOps& backend, int threads, bool marching,
                           const FrameBand& frame_band, Image& image) {
  const OpaqueSet opaque = opaque_set(scene);
  texels_.resize(static_cast<std::size_t>(threads));
  written_.assign(static_cast<std::size_t>(threads), 0);
  if (opaque.index.empty()) return;
  const LocalFields fields = local_fields(scene, blocks, opaque);
  const std::size_t pixels = image.pixel_count();
  if (marching) clip_.resize(pixels);
  const int band_count = (frame_band.rows() + kBandRows - 1) / kBandRows;
  std::atomic<int> next_band{0};
  // A list whose cells hold a value float arithmetic cannot take: with the
  // slices' ranges given nothing else reads the field, so this names it.
  std::atomic<std::size_t> non_finite_list{kNoList};
  const SliceRowScene rows{&camera, scene.width, scene.height, opaque.planes.data(), opaque.planes.size(),
                           domain.boxes.data(), domain.boxes.size()};
  const BandSetup setup{rows, backend.slice_row_setup, domain, fields.frames, blocks.size()};
  float* rgba = image.rgba();
  float* image_depth = image.depth();
  run_workers(threads, [&](int thread_index) {
    std::vector<PointList> lists(fields.grids.size());
    SliceRowPoints row;
    row.resize(scene.width);
    for (PointList& l : lists) l.reserve(static_cast<std::size_t>(scene.width) * kBandRows);
    auto& out = texels_[static_cast<std::size_t>(thread_index)];
    if (marching) out.reserve(pixels);
    std::uint64_t& written = written_[static_cast<std::size_t>(thread_index)];
    for (int band = next_band++; band < band_count; band = next_band++) {
      for (PointList& l : lists) l.count = 0;
      const int y0 = frame_band.y0 + band * kBandRows;
      list_band_points(setup, frame_band, y0, std::min(frame_band.y1, y0 + kBandRows), row, lists,
                       marching ? clip_.data() : nullptr);
      for (std::size_t g = 0; g < lists.size(); ++g) {
        PointList& l = lists[g];
        if (l.count == 0) continue;
        if (!sample_list(backend, fields.grids[g], l)) {
          non_finite_list.store(g);
          continue;
        }
        const SliceColoring& coloring = opaque.colorings[g % opaque.planes.size()];
        for (std::size_t i = 0; i < l.count; ++i) {
          const Color c = coloring.at(l.value[i]);
          if (marching) {
            out.push_back(Texel{l.pixel[i], l.depth[i], c.r, c.g, c.b});
          } else {  // the pixel is empty: under it is all there is
            float* dst = rgba + 4 * static_cast<std::size_t>(l.pixel[i]);
            dst[0] = c.r;
            dst[1] = c.g;
            dst[2] = c.b;
            dst[3] = 1.0f;
            image_depth[l.pixel[i]] = l.depth[i];
          }
        }
        written += marching ? 0 : l.count;
      }
    }
  });
  if (non_finite_list.load() != kNoList) {
    const std::size_t g = non_finite_list.load(), k = opaque.index[g % opaque.index.size()];
    std::visit(
        [&](const auto& v) {
          throw_if_non_finite_nodes(v);
          throw_if_non_finite_ghost_nodes(v);
          throw_first_non_finite(v);  // the spread of neighbouring values
        },
        select_field(blocks[g / opaque.index.size()], scene.slices[k].field, slice_key(k)));
  }
}

void OpaqueSlices::blend_under(Image& image, int threads) const {
  float* rgba = image.rgba();
  float* depth = image.depth();
  std::atomic<std::size_t> next_list{0};
  run_workers(threads, [&](int) {
    for (std::size_t list = next_list++; list < texels_.size(); list = next_list++)
      for (const Texel& t : texels_[list]) {
        const std::size_t p = static_cast<std::size_t>(t.pixel);
        float* dst = rgba + 4 * p;
        const float keep = 1.0f - dst[3];
        dst[0] += keep * t.r;
        dst[1] += keep * t.g;
        dst[2] += keep * t.b;
        dst[3] = 1.0f;  // an opaque slice ends the pixel
        if (depth[p] == std::numeric_limits<float>::infinity()) depth[p] = t.depth;
      }
  });
}

std::uint64_t OpaqueSlices::owned_pixels() const {
  std::uint64_t n = 0;
  for (const auto& list : texels_) n += list.size();
  for (std::uint64_t w : written_) n += w;
  return n;
}

}  // namespace vismo::detail
