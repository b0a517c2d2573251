// Planning of mixed scenes: fields, transfer and colour tables, block survey.
#include "mixed_scene.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "frame/placed_second.hpp"
#include "frame/survey_cache.hpp"
#include "require.hpp"
#include "volume_cells.hpp"
#include "vismo/error.hpp"
#include "vismo/detail/float_bits.hpp"
#include "vismo/detail/global_frame.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/short_gaps.hpp"

namespace vismo::detail {
namespace {

// Channel c of a ValueTable's rows (0 red, 1 green, 2 blue, 3 extinction)
// set to value(k) at node k, with each node's difference to the next (taken
// in float, as interpolating between the two stored values would).
template <class ValueAt>
void fill_channel(OwnedValueTable& t, int channel, ValueAt value) {
  std::vector<float> v(kValueTableSize);
  for (int k = 0; k < kValueTableSize; ++k) v[static_cast<std::size_t>(k)] = value(k);
  for (int k = 0; k < kValueTableSize; ++k) {
    float* row = t.rows.data() + static_cast<std::size_t>(k) * kValueTableRow + 2 * channel;
    row[0] = v[static_cast<std::size_t>(k)];
    row[1] = k + 1 < kValueTableSize ? v[static_cast<std::size_t>(k) + 1] - row[0] : 0.0f;
  }
}

// A colormap over values [lo, hi] on kValueTableSize nodes (no extinction).
void fill_colors(OwnedValueTable& t, const Colormap& map, double map_lo, double map_hi, double lo, double hi) {
  t.rows.assign(static_cast<std::size_t>(kValueTableSize) * kValueTableRow, 0.0f);
  std::vector<Color> c(kValueTableSize);
  for (int k = 0; k < kValueTableSize; ++k) {
    const double v = lo + (hi - lo) * k / (kValueTableSize - 1);
    c[static_cast<std::size_t>(k)] = map.at((v - map_lo) / (map_hi - map_lo));
  }
  fill_channel(t, 0, [&](int k) { return c[static_cast<std::size_t>(k)].r; });
  fill_channel(t, 1, [&](int k) { return c[static_cast<std::size_t>(k)].g; });
  fill_channel(t, 2, [&](int k) { return c[static_cast<std::size_t>(k)].b; });
  t.view.rows = t.rows.data();
  t.view.size = kValueTableSize;
  t.view.lo = static_cast<float>(lo);
  t.view.nodes_per_value = static_cast<float>((kValueTableSize - 1) / (hi - lo));
}

// The running integrals over the table position, in cells, of the transfer
// table `point` (its extinction times each colour channel, and its
// extinction) from the table's first node (at most 4095 cells times the
// largest extinction, 1e15: within float whatever the values' span), exactly for the functions its interpolation gives
// (linear across each cell: Simpson's rule is exact for their products),
// in double; each node's difference to the next is rounded from double,
// so that one cell's integral keeps its digits however large the sum.
void fill_integrals(OwnedValueTable& integrals, const OwnedValueTable& point) {
  integrals.rows.assign(point.rows.size(), 0.0f);
  const auto at = [&](int k, int channel) {
    return static_cast<double>(point.rows[static_cast<std::size_t>(k) * kValueTableRow + 2 * channel]);
  };
  double sum[4] = {};
  for (int k = 0; k < kValueTableSize; ++k) {
    float* row = integrals.rows.data() + static_cast<std::size_t>(k) * kValueTableRow;
    double next[4] = {sum[0], sum[1], sum[2], sum[3]};
    if (k + 1 < kValueTableSize) {
      const double s0 = at(k, 3), s1 = at(k + 1, 3);
      for (int c = 0; c < 3; ++c) {
        const double c0 = at(k, c), c1 = at(k + 1, c);
        next[c] += (s0 * c0 / 3.0 + (s0 * c1 + s1 * c0) / 6.0 + s1 * c1 / 3.0);
      }
      next[3] += 0.5 * (s0 + s1);
    }
    for (int c = 0; c < 4; ++c) {
      row[2 * c] = static_cast<float>(sum[c]);
      row[2 * c + 1] = static_cast<float>(next[c] - static_cast<double>(row[2 * c]));
      sum[c] = next[c];
    }
  }
  integrals.view = point.view;
  integrals.view.rows = integrals.rows.data();
}

int field_index(ScenePlan& plan, const std::string& name, const std::string& key) {
  for (std::size_t k = 0; k < plan.field_names.size(); ++k)
    if (plan.field_names[k] == name) return static_cast<int>(k);
  require(static_cast<int>(plan.field_names.size()) < kMaxSceneFields,
          key + ".field: a scene may sample at most " + std::to_string(kMaxSceneFields) +
              " distinct fields; '" + name + "' would be one more");
  plan.field_names.push_back(name);
  plan.field_keys.push_back(key);
  return static_cast<int>(plan.field_names.size()) - 1;
}

// SceneParams::volume_leap_steps: where isosurfaces set the step, the whole
// steps past the next one a lane may leap where only the volume can change
// the image, from the volume's step (resolved: the frame chooses the
// automatic one before it plans): floor(volume_step / step) - 1, at most
// 31 (beyond, a leap's additions cost more than the samples it saves);
// 0 for a volume alone, fixed stepping, exact refinement or a volume step
// below two steps.
float volume_leap_steps(const Scene& scene) {
  constexpr float kMostVolumeLeap = 31.0f;
  const RenderOptions& o = scene.options;
  if (!scene.volume || steps_by_volume_step(scene) || o.stepping != Stepping::adaptive ||
      o.refinement == HitRefinement::exact ||
      !(o.volume_step > 0.0f) || !(o.step > 0.0f))
    return 0.0f;
  return std::clamp(std::floor(o.volume_step / o.step) - 1.0f, 0.0f, kMostVolumeLeap);
}

// The range of the values float holds: a NaN would raise FE_INVALID in the
// compares, and the survey refuses the bad node, naming it, right after.
template <class T>
void min_max(const FieldView<T>& v, double& lo, double& hi) {
  const Dims3 d = v.dims();
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i) {
        if (!holds_in_float(v(i, j, k))) continue;
        const double x = static_cast<double>(v(i, j, k));
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
}

}  // namespace

bool preintegrates(const Scene& scene) {
  const VolumeIntegration v = scene.options.volume_integration;
  return v == VolumeIntegration::preintegrated ||
         (v == VolumeIntegration::automatic && steps_by_volume_step(scene));
}

bool needs_scene_marcher(const Scene& scene) {
  if (scene.volume) return true;
  for (const Slice& s : scene.slices)
    if (translucent(s)) return true;
  for (const Isosurface& s : scene.isosurfaces)
    if (s.field != scene.isosurfaces.front().field) return true;
  return false;
}

ScenePlan plan_scene(const Scene& scene, const std::vector<FieldSet>& blocks, const IsoParams& iso) {
  ScenePlan plan;
  plan.params.iso = iso;
  // Field 0 first: the volume's field when there is one (its fresh-lane
  // marker lives in RayBatch::f).
  if (scene.volume) plan.params.volume_field = field_index(plan, scene.volume->field, "scene.volume");
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k)
    plan.params.iso_field[k] =
        field_index(plan, scene.isosurfaces[k].field, "scene.isosurfaces[" + std::to_string(k) + "]");
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    if (!translucent(s)) continue;
    const std::string key = "scene.slices[" + std::to_string(k) + "]";
    SliceParams& sp = plan.params.slice[plan.params.slice_count++];
    sp.field = field_index(plan, s.field, key);
    sp.opacity = s.opacity;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    if (s.range) {
      lo = s.range->lo;
      // lo == hi is a step (Slice::range): values above lo take the map's end.
      hi = s.range->hi > lo ? s.range->hi : lo + 1e-6 * std::max(1.0, std::fabs(lo));
    } else {
      for (const FieldSet& set : blocks)
        std::visit([&](const auto& v) { min_max(v, lo, hi); }, select_field(set, s.field, key));
      if (!(hi > lo)) hi = lo + 1.0;  // a constant field maps to the colormap's start
    }
    require(hi - lo >= kSmallestTableSpan, key + ".range: spans less than 1e-30 (given, or the field's values); "
                                                 "rescale the field or widen the range");
    plan.slice_colors.emplace_back();
    fill_colors(plan.slice_colors.back(), s.colormap, lo, hi, lo, hi);
    plan.slice_planes.push_back({s.plane.point, s.plane.normal / length(s.plane.normal)});
  }
  if (plan.field_names.empty()) field_index(plan, std::string(), "scene");
  plan.params.field_count = static_cast<int>(plan.field_names.size());
  for (int s = 0; s < plan.params.slice_count; ++s)
    plan.params.slice[s].colors = plan.slice_colors[static_cast<std::size_t>(s)].view;

  if (scene.volume && !scene.volume->transfer.extinction.empty()) {
    const TransferFunction& tf = scene.volume->transfer;
    const double lo = tf.extinction.front().value, hi = tf.extinction.back().value;
    OwnedValueTable& t = plan.transfer;
    fill_colors(t, tf.colormap, tf.range_lo, tf.range_hi, lo, hi);
    fill_channel(t, 3, [&](int k) {
      return static_cast<float>(tf.extinction_at(lo + (hi - lo) * k / (kValueTableSize - 1)));
    });
    // Where the table can be non-zero: between stops with extinction, widened
    // by one table cell (interpolation reaches that far).
    const double cell = (hi - lo) / (kValueTableSize - 1);
    for (std::size_t k = 0; k + 1 < tf.extinction.size(); ++k) {
      const ExtinctionStop &a = tf.extinction[k], &b = tf.extinction[k + 1];
      if (!(a.extinction > 0.0 || b.extinction > 0.0)) continue;
      // Stops lie within float (validation), their margins may not: clamped,
      // which compares with every value float holds as the infinity would.
      const float from = float_clamped(a.value - cell), to = float_clamped(b.value + cell);
      if (!plan.visible_values.empty() && from <= plan.visible_values.back().second)
        plan.visible_values.back().second = to;
      else
        plan.visible_values.emplace_back(from, to);
    }
    plan.params.has_volume = !plan.visible_values.empty();
    if (plan.params.has_volume) {
      plan.params.volume_lo = plan.visible_values.front().first;
      plan.params.volume_hi = plan.visible_values.back().second;
    }
    plan.params.transfer = t.view;
    plan.params.inv_unit_distance = static_cast<float>(1.0 / tf.unit_distance);
    plan.params.shading = scene.volume->shading;
    if (preintegrates(scene)) {
      fill_integrals(plan.integrals, t);
      plan.params.preintegrated = true;
      plan.params.integrals = plan.integrals.view;
      plan.params.preintegration_span = static_cast<float>(kPreintegrationCells * cell);
      plan.params.preintegration_limit =
          static_cast<float>(std::min(1e30 / static_cast<double>(t.view.nodes_per_value),
                                      static_cast<double>(std::numeric_limits<float>::max())));
    }
  }
  plan.params.jitter = scene.options.jitter;
  plan.params.volume_leap_steps = volume_leap_steps(scene);
  return plan;
}

namespace {

// SceneParams::max_difference of the fields the leaps read (isosurfaces'
// and the volume's) over the block's active cells, and adaptive stepping on
// when every one is finite.
void read_leap_bounds(const std::vector<AnyField>& fields, const std::vector<std::shared_ptr<const BlockTable>>& tables,
                      SurveyedBlock& b,
                      int threads, BoxDifferencesFloat box_differences) {
  SceneParams& p = b.params;
  bool read[kMaxSceneFields] = {};
  for (int k = 0; k < p.iso.count; ++k) read[p.iso_field[k]] = true;
  if (p.has_volume) read[p.volume_field] = true;
  bool finite = true;
  for (int k = 0; k < p.field_count; ++k) {
    if (!read[k]) continue;
    float(&out)[3] = p.max_difference[k];
    std::visit(
        [&](const auto& view) {
          active_max_difference(view, *tables[static_cast<std::size_t>(k)], *b.active_cells, out, threads, nullptr,
                                box_differences);
        },
        fields[static_cast<std::size_t>(k)]);
    finite = finite && std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
  }
  p.adaptive = finite;
}

// Whether the leaps' slopes and their products with a few steps stay in
// float. A field changes along a ray by at most sum_a G_a / spacing_a per
// unit t (G: max_difference per voxel), which tiny spacing or huge
// differences take beyond float; the leap tests multiply it by up to ~44
// steps of at most 8 voxels along an axis. Past that they would overflow
// (FE_OVERFLOW in a host that traps it): such a block takes fixed steps.
bool leap_slopes_hold_in_float(const SceneParams& p, Vec3d spacing) {
  constexpr double kLargestSlope = std::numeric_limits<float>::max() / 4096.0;
  for (int k = 0; k < p.field_count; ++k) {
    const float(&g)[3] = p.max_difference[k];
    double per_voxel = 0.0, per_unit_t = 0.0;
    for (int a = 0; a < 3; ++a) {
      if (!holds_in_float(g[a])) return false;
      per_voxel += g[a];
      per_unit_t += g[a] / spacing[a];
    }
    if (!(per_voxel <= kLargestSlope && per_unit_t <= kLargestSlope)) return false;
  }
  return true;
}

// One field's block table and active marks.
struct FieldSurvey {
  std::shared_ptr<const BlockTable> table;
  std::shared_ptr<const CellMarks> marks;
};

// survey_active_cells of one field, or the publish's survey of it with
// these levels and bounds (made on first use), shared with the publish.
template <class T>
FieldSurvey survey_levels(const FieldView<T>& view, int edge, const float* levels, int count, float* differences,
                          float* second, const SurveyOptions& options) {
  if (options.surveys == nullptr) {
    CellMarks marks;
    auto table = std::make_shared<const BlockTable>(survey_active_cells(
        view, edge, levels, count, marks, differences, second, options.threads, options.survey_rows,
        options.box_differences));
    return {std::move(table), std::make_shared<const CellMarks>(std::move(marks))};
  }
  const LevelSurvey& s = options.surveys->level_survey(view, edge, levels, count, differences != nullptr,
                                                       second != nullptr, options.threads, options.survey_rows,
                                                       options.box_differences);
  if (differences != nullptr) std::copy(s.max_difference, s.max_difference + 3, differences);
  if (second != nullptr) std::copy(s.second, s.second + 3, second);
  return {s.table, s.active_cells};
}

// The marks of `b` to change: its own copy, made on the first change (until
// then they may be the publish's, which other frames read).
class OwnMarks {
 public:
  explicit OwnMarks(SurveyedBlock& b) : b_(b) {}
  /// The marks as they stand, without copying them.
  const CellMarks* peek() const { return b_.active_cells.get(); }
  CellMarks& operator*() {
    if (!own_) {
      own_ = std::make_shared<CellMarks>(*b_.active_cells);
      b_.active_cells = own_;
    }
    return *own_;
  }
  /// Marks `cells` active, copying the marks only when there is one.
  void mark(const std::vector<std::size_t>& cells) {
    if (cells.empty()) return;
    CellMarks& own = **this;
    for (const std::size_t m : cells) own[m] = 1;
  }

 private:
  SurveyedBlock& b_;
  std::shared_ptr<CellMarks> own_;
};

// Whether the block has a neighbour below it along `axis` whose last
// nodes its low ghost layers hold (what the segments it owns can reach).
template <class T>
bool has_low_neighbour_in_ghosts(const FieldView<T>& view, int axis) {
  return view.placement()->offset[axis] > 0 && view.ghost_below(axis) >= 1;
}

// A lattice march's block integrates, whole, every segment of a ray whose
// bounding box's high corner its half-open region holds (kernels/volume.hpp,
// scene_step): one that straddles a low face towards a neighbour reaches up
// to a step (a voxel at step 1) into the neighbour's last cells, which the
// block's low ghost layers hold, while its runs only know its own macro
// cells (the first of which its rays meet also in those ghost layers:
// reach_into_low_ghosts). So a macro cell on such a face is marched also
// where the ghost layers below it (the G nodes past the face, G nodes wider
// on each side along the face: a segment reaches up to a step across it)
// hold values that `marches(lo, hi)` says need marching (a visible value,
// an isosurface's level); where they need none, a segment the cell's runs
// miss meets nothing in any block. (Its segments stay below its high faces.)
template <class T, class Marches>
void mark_faces_seen_through_ghosts(const FieldView<T>& view, const BlockTable& table, Marches marches,
                                    OwnMarks& own_marks) {
  const Dims3 n = view.dims();
  const std::int64_t B = table.block_size;
  for (int a = 0; a < 3; ++a) {
    if (!has_low_neighbour_in_ghosts(view, a)) continue;
    const std::int64_t G = view.ghost_below(a);
    // The nodes along `axis` that macro cell m's ghost patch spans.
    const auto span = [&](int axis, int m, std::int64_t& from, std::int64_t& to) {
      from = std::max<std::int64_t>(m * B - G, -view.ghost_below(axis));
      to = std::min<std::int64_t>(std::min<std::int64_t>((m + 1) * B, n[axis] - 1) + G,
                                  n[axis] - 1 + view.ghost_above(axis));
    };
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int mv = 0; mv < table.cells[v]; ++mv)
      for (int mu = 0; mu < table.cells[u]; ++mu) {
        int cell[3];
        cell[a] = 0;
        cell[u] = mu;
        cell[v] = mv;
        const std::size_t m = table.index(cell[0], cell[1], cell[2]);
        if ((*own_marks.peek())[m] != 0) continue;
        std::int64_t u0, u1, v0, v1;
        span(u, mu, u0, u1);
        span(v, mv, v0, v1);
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (std::int64_t ja = -G; ja <= -1; ++ja)
          for (std::int64_t jv = v0; jv <= v1; ++jv)
            for (std::int64_t ju = u0; ju <= u1; ++ju) {
              std::int64_t node[3];
              node[a] = ja;
              node[u] = ju;
              node[v] = jv;
              const float value = static_cast<float>(view(node[0], node[1], node[2]));
              lo = std::min(lo, value);
              hi = std::max(hi, value);
            }
        if (marches(lo, hi)) (*own_marks)[m] = 1;
      }
  }
}

// The levels of p's isosurfaces of scene field k, into `levels`; returns
// how many.
int levels_of_field(const SceneParams& p, int k, float (&levels)[kMaxIsosurfaces]) {
  int count = 0;
  for (int s = 0; s < p.iso.count; ++s)
    if (p.iso_field[s] == k) levels[count++] = p.iso.level[s];
  return count;
}

// Marks the macro cells of the volume's table whose range meets a value
// the transfer function makes visible.
void mark_visible_cells(const BlockTable& volume, const std::vector<std::pair<float, float>>& visible_values,
                        CellMarks& marks) {
  for (std::size_t m = 0; m < volume.size(); ++m)
    if (meets_visible(visible_values, volume.min[m], volume.max[m])) marks[m] = 1;
}

// A segment a block owns (the high corner of its bounding box in the
// block's region) lies within a step below the block's low faces, but need
// not pass through the region: one that crosses two faces in a step, near
// their edge, can go from the neighbour below along x through the one
// diagonally below to the one below along y, its high corner in the block
// none of them is. So the block's rays are set up, and its first macro
// cells met, also in the ghost layers below each low face towards a
// neighbour (a run there starts on the lattice before the ray reaches the
// region, and the segments it marches but does not own it leaves alone).
template <class T>
void reach_into_low_ghosts(const FieldView<T>& view, BlockFrame& frame) {
  for (int a = 0; a < 3; ++a) {
    if (!has_low_neighbour_in_ghosts(view, a)) continue;
    frame.reach_below[a] = view.ghost_below(a) * frame.spacing[a];
    frame.box.lo[a] = std::max(frame.domain.lo[a], frame.box.lo[a] - frame.reach_below[a]);
  }
}

// A mixed scene of disjoint placed blocks marches the global lattice
// segment by segment (kernels/volume.hpp, scene_step), its hits kept by the
// segment's owner: each field enters the global frame, and the macro cells
// on its low faces are marked where the ghost layer needs them marched
// (mark_faces_seen_through_ghosts). Called once the block's other marks
// are made, which it then need not look at again.
template <class T>
void enter_segment_lattice(const ScenePlan& plan, const std::vector<AnyField>& fields,
                           const std::vector<std::shared_ptr<const BlockTable>>& tables, BlockFrame& frame,
                           SceneGrids<T>& grids, OwnMarks& own_marks) {
  const SceneParams& p = plan.params;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const FieldView<T>& view = std::get<FieldView<T>>(fields[k]);
    enter_global_frame(view, GlobalMarch::segments_by_owner, frame, grids.field[k]);
    float levels[kMaxIsosurfaces];
    const int count = levels_of_field(p, static_cast<int>(k), levels);
    const bool volume = p.has_volume && p.volume_field == static_cast<int>(k);
    const auto marches = [&](float lo, float hi) {
      return holds_a_level(lo, hi, levels, count) || (volume && meets_visible(plan.visible_values, lo, hi));
    };
    mark_faces_seen_through_ghosts(view, *tables[k], marches, own_marks);
  }
  reach_into_low_ghosts(std::get<FieldView<T>>(fields.front()), frame);
}

// The placed blocks' near-miss checks (survey_block), the same in every
// block and the assembled grid: the margin is the frame's, and every macro
// cell whose values come within it of a level is marched, so that each
// sample a check reads (a lattice point within the margin, and the one
// after it) is marched by every block that holds it, however the blocks'
// macro cells fall. (A sample interpolates its cell's nodes, which lie in
// the range of any macro cell holding that cell.) The widening takes a
// margin of rounding on top.
void mark_cells_within_margin(const BlockTable& table, const IsoParams& iso, float margin, OwnMarks& own_marks) {
  if (!(margin > 0.0f)) return;
  const CellMarks& marks = *own_marks.peek();
  std::vector<std::size_t> added;
  for (std::size_t m = 0; m < table.size(); ++m) {
    if (marks[m] != 0) continue;
    const float widen = 1.0001f * margin + 1e-6f * std::max(std::fabs(table.min[m]), std::fabs(table.max[m]));
    if (holds_a_level(table.min[m] - widen, table.max[m] + widen, iso.level, iso.count)) added.push_back(m);
  }
  own_marks.mark(added);
}

}  // namespace

int survey_edge(int block_size, const Dims3& nodes) {
  constexpr int kAutomaticEdge = 4;
  if (block_size == kAutomaticBlockSize) return kAutomaticEdge;
  return block_size > 0 ? block_size : static_cast<int>(std::max({nodes.x, nodes.y, nodes.z}));
}

SurveyedBlock survey_block(const ScenePlan& plan, const FieldSet& set, const SurveyOptions& options) {
  const SceneParams& p = plan.params;
  std::vector<AnyField> fields;
  for (std::size_t k = 0; k < plan.field_names.size(); ++k) {
    fields.push_back(select_field(set, plan.field_names[k], plan.field_keys[k]));
    require(fields.back().index() == fields.front().index(),
            plan.field_keys[k] + ".field: '" + field_name(fields.back()) +
                "' must have the element type (float or double) of '" + field_name(fields.front()) +
                "': the fields of one scene are sampled together");
  }
  // Isosurfaces of one field alone read the bounds in the survey's own pass
  // (over the cells their levels mark, which are then all the active ones).
  const bool levels_alone = fields.size() == 1 && !p.has_volume && p.slice_count == 0;
  const bool adaptive_alone = levels_alone && options.adaptive_step && p.iso.count > 0;
  const bool near_misses = levels_alone && options.near_misses;
  // Placed blocks share the frame's margin (placed_near_misses).
  const bool placed = std::visit([](const auto& v) { return v.placement().has_value(); }, fields.front());
  const bool placed_near_misses = near_misses && placed && options.placed_correction_bound >= 0.0f;
  SurveyedBlock b;
  OwnMarks own_marks(b);
  bool segment_lattice = false;  // the block marches the global lattice segment by segment
  // A mixed scene's isosurfaces get their near-miss margins from their own
  // field's second differences over the cells holding its levels.
  const bool mixed_near_misses = !levels_alone && options.near_misses;
  float field_second[kMaxSceneFields][3] = {};
  std::vector<std::shared_ptr<const BlockTable>> tables;
  float differences[3] = {}, second[3] = {};
  std::visit(
      [&](const auto& first) {
        using T = typename std::decay_t<decltype(first)>::value_type;
        const Dims3 n = first.dims();
        const int edge = survey_edge(options.block_size, n);
        SceneGrids<T> grids;
        grids.count = static_cast<int>(fields.size());
        for (std::size_t k = 0; k < fields.size(); ++k) {
          const FieldView<T>& view = std::get<FieldView<T>>(fields[k]);
          grids.field[k] = make_grid_access(view);
          float levels[kMaxIsosurfaces];
          const int count = levels_of_field(p, static_cast<int>(k), levels);
          // (A mixed scene's second differences come with its first ones,
          // which it does not read: the survey folds them together.)
          const bool field_near_misses = mixed_near_misses && count > 0;
          float field_differences[3] = {};
          float* const first_out =
              field_near_misses ? field_differences : adaptive_alone || near_misses ? differences : nullptr;
          float* const second_out =
              field_near_misses ? field_second[k] : near_misses && !placed_near_misses ? second : nullptr;
          const FieldSurvey field = survey_levels(view, edge, levels, count, first_out, second_out, options);
          tables.push_back(field.table);
          if (k == 0) {
            b.active_cells = field.marks;
          } else {
            CellMarks& marks = *own_marks;
            for (std::size_t m = 0; m < marks.size(); ++m) marks[m] |= (*field.marks)[m];
          }
        }
        b.frame = BlockFrame{first.bounds(), first.origin(), first.spacing()};
        // Placed blocks of isosurface scenes march in the global frame.
        if (levels_alone && first.placement())
          enter_global_frame(first, p.iso.refinement != kExactRefinement ? GlobalMarch::hits_by_point : GlobalMarch::cell_walk,
                             b.frame, grids.field[0]);
        // A volume alone may take coarser macro cells (volume_table).
        if (p.has_volume && fields.size() == 1 && p.iso.count == 0 && p.slice_count == 0 &&
            takes_coarse_volume_cells(options.coarse_volume_extinction, first.spacing())) {
          std::shared_ptr<const BlockTable> table = volume_table(tables[0], first.dims(), plan.visible_values);
          if (table != tables[0]) {
            tables[0] = table;
            b.active_cells = std::make_shared<const CellMarks>(table->size(), std::uint8_t{0});
          }
        }
        if (p.has_volume) mark_visible_cells(*tables[static_cast<std::size_t>(p.volume_field)], plan.visible_values, *own_marks);
        // Mixed scenes of disjoint blocks segment by segment (blocks that
        // share their faces tile the domain with their boxes, and keep no
        // ghost layer below them for the segments they would own: their
        // own frames).
        segment_lattice = !levels_alone && first.placement() && first.placement()->ownership == Ownership::disjoint;
        if (segment_lattice) enter_segment_lattice(plan, fields, tables, b.frame, grids, own_marks);
        b.grids = grids;
      },
      fields.front());
  b.table = tables.front();
  b.params = p;
  b.params.lattice = segment_lattice;
  const BlockTable& table = *b.table;
  const double B = table.block_size;
  // Translucent slices' cells below are marked before the differences are
  // read: a lane leaps by every field's bound in every cell it marches.
  for (int s = 0; s < p.slice_count; ++s) {
    const Plane& plane = plan.slice_planes[static_cast<std::size_t>(s)];
    SliceParams& sp = b.params.slice[s];
    for (int a = 0; a < 3; ++a) sp.normal[a] = static_cast<float>(plane.normal[a] * b.frame.spacing[a]);
    sp.offset = static_cast<float>(dot(plane.normal, plane.point - b.frame.origin));
    // Macro cells the plane passes through (corner distances of both signs),
    // with a margin of a thousandth of a cell for rounding.
    CellMarks& marks = *own_marks;
    for (int c = 0; c < table.cells[2]; ++c)
      for (int bb = 0; bb < table.cells[1]; ++bb)
        for (int a = 0; a < table.cells[0]; ++a) {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (int corner = 0; corner < 8; ++corner) {
            const double i = (a + (corner & 1)) * B, j = (bb + ((corner >> 1) & 1)) * B,
                         k = (c + ((corner >> 2) & 1)) * B;
            const double d = sp.normal[0] * i + sp.normal[1] * j + sp.normal[2] * k - sp.offset;
            lo = std::min(lo, d);
            hi = std::max(hi, d);
          }
          // (In a lattice march a voxel more: a segment the cell's block owns
          // reaches a voxel past its low faces.)
          const double margin = (1e-3 * B + (b.params.lattice ? 1.0 : 0.0)) *
                                (std::fabs(sp.normal[0]) + std::fabs(sp.normal[1]) + std::fabs(sp.normal[2]));
          if (lo <= margin && hi >= -margin) marks[table.index(a, bb, c)] = 1;
        }
    // A lattice march's rays are in global grid units: its kernel measures
    // from global node 0, as every block alike.
    if (b.params.lattice) sp.offset = static_cast<float>(dot(plane.normal, plane.point - b.frame.domain.lo));
  }
  // A block marching in its own frame marches the short gaps between its
  // features rather than searching across them (short_gaps.hpp), marked
  // before the slope bounds are read: a lane leaps by them in the gaps too.
  // (A lattice march keeps the marks its blocks and the assembled grid
  // agree on, docs/compositing.md; the gaps were measured in own frames only.)
  if (!levels_alone && !b.params.lattice) own_marks.mark(short_gap_cells(table, *own_marks.peek()));
  if (adaptive_alone) {
    std::copy(differences, differences + 3, b.params.max_difference[0]);
    b.params.adaptive = true;
  } else if (options.adaptive_step && !levels_alone && (!p.has_volume || p.volume_leap_steps > 0.0f)) {
    // A volume's extinction is non-zero over most of the cells it marks, so
    // without leaps where it absorbs lanes rarely leap, and the bounds and
    // the leap tests cost more than the samples saved (docs/performance.md).
    read_leap_bounds(fields, tables, b, options.threads, options.box_differences);
  }
  // A lattice march integrates each segment from the lattice points every
  // block samples alike: leaps there skip only samples that change nothing.
  if (b.params.lattice) b.params.volume_leap_steps = 0.0f;
  if (b.params.adaptive && !leap_slopes_hold_in_float(b.params, b.frame.spacing)) b.params.adaptive = false;
  if (placed_near_misses) {
    b.correction_bound = options.placed_correction_bound;
    mark_cells_within_margin(table, p.iso, b.correction_bound, own_marks);
  } else if (near_misses) {
    b.correction_bound = quadratic_correction_bound(second);
  }
  if (mixed_near_misses)
    for (int k = 0; k < p.iso.count; ++k) b.params.near_margin[k] = quadratic_correction_bound(field_second[p.iso_field[k]]);
  return b;
}

std::array<float, 3> placed_level_second(const AnyField& field, const float* levels, int count,
                                         const SurveyOptions& options) {
  return std::visit(
      [&](const auto& view) {
        if (!view.placement()) return std::array<float, 3>{0.0f, 0.0f, 0.0f};
        const Dims3 n = view.dims();
        const int edge = survey_edge(options.block_size, n);
        // The bounds survey_block reads for such a block: first differences, no second ones.
        float differences[3] = {};
        const FieldSurvey s = survey_levels(view, edge, levels, count, differences, nullptr, options);
        return level_cell_second_differences(view, *s.table, *s.marks, levels, count, options.threads);
      },
      field);
}

}  // namespace vismo::detail
