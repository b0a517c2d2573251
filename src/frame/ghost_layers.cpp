// The plan of the ghost layers disjoint blocks lack, and the completion of
// one process's blocks from each other (ghost_exchange.cpp: across ranks).
#include "frame/ghost_layers.hpp"

#include <algorithm>
#include <cstring>
#include <set>
#include <utility>

#include "frame/ghost_copy.hpp"
#include "frame/plan.hpp"
#include "thread_count.hpp"

namespace vismo::detail {
namespace {

NodeBox intersection(const NodeBox& a, const NodeBox& b) {
  NodeBox r;
  for (int x = 0; x < 3; ++x) {
    r.lo[x] = std::max(a.lo[x], b.lo[x]);
    r.hi[x] = std::min(a.hi[x], b.hi[x]);
  }
  return r;
}

// The nodes an extent reads with `below` and `above` layers.
NodeBox readable_box(const GhostExtent& e, const int* below, const int* above) {
  NodeBox b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = e.first[a] - below[a];
    b.hi[a] = e.first[a] + e.owned[a] + above[a];
  }
  return b;
}

// The nodes `e` gives other blocks: its owned nodes and, where it meets a
// non-periodic face of the global grid, its ghost layers beyond that face
// (which no block owns, and which a neighbour's layers reach along the
// face), shifted by `shift`.
NodeBox provided_box(const GhostExtent& e, const std::int64_t* shift) {
  NodeBox b;
  for (int a = 0; a < 3; ++a) {
    const bool at_low_face = !e.periodic[a] && e.first[a] == 0;
    const bool at_high_face = !e.periodic[a] && e.first[a] + e.owned[a] == e.global[a];
    b.lo[a] = e.first[a] - (at_low_face ? e.below[a] : 0) + shift[a];
    b.hi[a] = e.first[a] + e.owned[a] + (at_high_face ? e.above[a] : 0) + shift[a];
  }
  return b;
}

// The layers `e` holds once completed: kCompletedGhostLayers on each side
// that has nodes beyond it (a neighbour, or the wrap of a periodic axis).
GhostTarget wanted_layers(const GhostExtent& e, std::size_t index) {
  GhostTarget t;
  t.extent = index;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t room_below = e.periodic[a] ? kCompletedGhostLayers : e.first[a];
    const std::int64_t room_above = e.periodic[a] ? kCompletedGhostLayers : e.global[a] - e.first[a] - e.owned[a];
    t.below[a] = std::max<int>(e.below[a], static_cast<int>(std::min<std::int64_t>(kCompletedGhostLayers, room_below)));
    t.above[a] = std::max<int>(e.above[a], static_cast<int>(std::min<std::int64_t>(kCompletedGhostLayers, room_above)));
  }
  return t;
}

bool lacks_layers(const GhostExtent& e, const GhostTarget& t) {
  for (int a = 0; a < 3; ++a)
    if (t.below[a] != e.below[a] || t.above[a] != e.above[a]) return true;
  return false;
}

// The pieces that fill `t` (appended to `pieces`), when the nodes the
// extents provide fill every node it lacks exactly once; false (and
// nothing appended) when some node has no provider among them, or two.
bool fill_pieces(const std::vector<GhostExtent>& extents, const GhostTarget& t, std::vector<GhostPiece>& pieces) {
  const GhostExtent& e = extents[t.extent];
  const NodeBox wanted = readable_box(e, t.below, t.above);
  const NodeBox held = readable_box(e, e.below, e.above);
  const std::uint64_t missing = wanted.nodes() - held.nodes();
  std::uint64_t found = 0;
  const std::size_t first_piece = pieces.size();
  for (std::size_t o = 0; o < extents.size(); ++o) {
    const GhostExtent& owner = extents[o];
    if (owner.name != e.name) continue;
    // Whole periods along periodic axes: -1, 0, +1.
    for (int sz = -1; sz <= 1; ++sz)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sx = -1; sx <= 1; ++sx) {
          const int s[3] = {sx, sy, sz};
          std::int64_t shift[3];
          bool valid = true;
          for (int a = 0; a < 3; ++a) {
            valid = valid && (s[a] == 0 || e.periodic[a]);
            shift[a] = s[a] * e.global[a];
          }
          if (!valid || (o == t.extent && sx == 0 && sy == 0 && sz == 0)) continue;
          GhostPiece p;
          p.box = intersection(wanted, provided_box(owner, shift));
          if (p.box.empty()) continue;
          p.target = t.extent;
          p.owner = o;
          for (int a = 0; a < 3; ++a) p.shift[a] = shift[a];
          p.fetched = p.box.nodes() - intersection(p.box, held).nodes();
          found += p.fetched;
          pieces.push_back(p);
        }
  }
  if (found == missing) return true;
  pieces.resize(first_piece);
  return false;
}

// The index in `set` of the field a scene element names (empty: the first),
// set.size() when the block has none of that name (the frame's checks name it).
std::size_t selected_index(const FieldSet& set, const std::string& selector) {
  if (selector.empty()) return 0;
  for (std::size_t f = 0; f < set.size(); ++f)
    if (field_name(set[f]) == selector) return f;
  return set.size();
}

}  // namespace

std::vector<std::string> fields_fetching_ghosts(const Scene& scene) {
  std::vector<std::string> fields;
  if (!scene.options.fetch_ghost_layers) return fields;
  for (const Isosurface& iso : scene.isosurfaces) fields.push_back(iso.field);
  if (scene.volume) fields.push_back(scene.volume->field);
  return fields;
}

std::vector<GhostExtent> ghost_extents(const std::vector<FieldSet>& blocks, const std::vector<std::string>& fields,
                                       int rank) {
  std::vector<GhostExtent> extents;
  std::set<std::pair<std::size_t, std::size_t>> taken;  // (block, field) already an extent
  std::set<std::string> seen;
  for (const std::string& selector : fields) {
    if (!seen.insert(selector).second) continue;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const std::size_t f = selected_index(blocks[b], selector);
      if (f == blocks[b].size() || !taken.insert({b, f}).second) continue;
      std::visit(
          [&](const auto& view) {
            const auto& placement = view.placement();
            if (!placement || placement->ownership != Ownership::disjoint) return;
            GhostExtent e;
            e.rank = rank;
            e.block = static_cast<std::uint32_t>(b);
            e.field = static_cast<std::uint32_t>(f);
            e.name = selector;
            e.is_double = std::is_same_v<typename std::decay_t<decltype(view)>::value_type, double>;
            for (int a = 0; a < 3; ++a) {
              e.first[a] = placement->offset[a];
              e.owned[a] = view.owned_dims()[a];
              e.global[a] = placement->global[a];
              e.periodic[a] = placement->periodic[a];
              e.below[a] = view.ghost_below(a);
              e.above[a] = static_cast<int>(view.dims()[a] - view.owned_dims()[a]) + view.ghost_above(a);
            }
            extents.push_back(std::move(e));
          },
          blocks[b][f]);
    }
  }
  return extents;
}

GhostPlan plan_ghost_layers(const std::vector<GhostExtent>& extents) {
  GhostPlan plan;
  for (std::size_t i = 0; i < extents.size(); ++i) {
    const GhostTarget t = wanted_layers(extents[i], i);
    if (lacks_layers(extents[i], t) && fill_pieces(extents, t, plan.pieces)) plan.targets.push_back(t);
  }
  return plan;
}

CompletedBlocks complete_ghost_layers(const std::vector<FieldSet>& blocks, const std::vector<std::string>& fields,
                                      int threads) {
  const FrameClock::time_point start = FrameClock::now();
  CompletedBlocks out{blocks, {}, 0, 0};
  if (fields.empty()) return out;
  const std::vector<GhostExtent> extents = ghost_extents(blocks, fields, 0);
  const GhostPlan plan = plan_ghost_layers(extents);
  RankCompletion(plan, extents, blocks, 0).finish(resolve_thread_count(threads), out);
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace vismo::detail
