// Field statistics for isosurface levels given as mean + k sigma: stable
// moments per block, merged exactly across blocks and ranks (Chan et al.).
#pragma once

#include <cstdint>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/field.hpp"
#include "vismo/field_set.hpp"
#include "vismo/scene.hpp"

namespace vismo {

/// Count, mean and sum of squared deviations from the mean (M2) of a set of
/// values. Never a sum of squares, so the variance of values far from zero
/// keeps its digits.
struct Moments {
  std::int64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;

  /// Population variance M2 / count (0 for no values).
  double variance() const { return count > 0 ? m2 / static_cast<double>(count) : 0.0; }
  double standard_deviation() const;
};

/// The moments of the union of two sets (Chan, Golub and LeVeque's pairwise
/// update). Deterministic: the same inputs in the same order give the same bits.
Moments merge_moments(const Moments& a, const Moments& b);

/// The moments of every node `block` owns (ghost layers and a disjoint block's gap node excluded):
/// two passes per x-row (mean, then squared deviations), rows merged with
/// merge_moments. Throws InvalidArgument naming the field and the node when
/// a value is not finite.
Moments field_moments(const AnyField& block);

/// True when any isosurface has a `statistic` to resolve.
bool has_level_statistics(const Scene& scene);

/// `scene` with every isosurface's statistic replaced by its level
/// mean + sigmas * standard deviation of `moments`, and the statistic removed.
/// Throws InvalidArgument (naming scene.isosurfaces[k]) for a non-finite
/// sigmas or when moments hold no values.
Scene resolve_level_statistics(const Scene& scene, const Moments& moments);

/// One process: the moments of `blocks` merged in the order given (shared
/// face nodes count once per block that holds them), then resolved.
Scene resolve_level_statistics(const Scene& scene, const std::vector<AnyField>& blocks);
/// The same over several fields per block: each isosurface takes the
/// statistics of the field it names.
Scene resolve_level_statistics(const Scene& scene, const std::vector<FieldSet>& blocks);

/// Collective: the moments of every rank's `blocks`, merged block by block
/// in rank order, so every rank gets the same bits, equal to one process
/// given all blocks in rank order. A bad value on any rank throws the same
/// CollectiveError on every rank.
Moments global_field_moments(Communicator& comm, const std::vector<AnyField>& blocks);

}  // namespace vismo
