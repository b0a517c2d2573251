// Direct send: position i owns the i-th of P equal pixel ranges of the
// region and receives it, in one round, from every position whose screen
// rectangle touches it; ranks that show nothing there send nothing.
#include "strategies.hpp"

namespace vismo::detail {

SparseImage direct_send(const CompositeGroup& group, SparseImage local) {
  const int p = group.size();
  const int me = group.position;
  const std::vector<std::int64_t> cuts = even_cuts(0, group.pixels, p);
  const auto range_begin = [&](int i) { return i == 0 ? std::int64_t{0} : cuts[static_cast<std::size_t>(i - 1)]; };
  const auto range_end = [&](int i) { return i == p - 1 ? group.pixels : cuts[static_cast<std::size_t>(i)]; };
  const auto touches = [&](int sender, int owner) {
    return rect_touches_range(group.bounds_at[static_cast<std::size_t>(sender)], group.region_width,
                              range_begin(owner), range_end(owner));
  };

  std::vector<SparseImage> parts = split_sparse_image(local, cuts);
  for (int i = 0; i < p; ++i)
    if (i != me && touches(me, i)) send_piece(group, parts[static_cast<std::size_t>(i)], i, kTagDirect);

  SparseImage result(range_begin(me), range_end(me) - range_begin(me));
  result.fill_rest_inactive();
  for (int i = 0; i < p; ++i) {
    if (!touches(i, me)) continue;  // nothing of rank i shows in my range
    SparseImage part = i == me ? std::move(parts[static_cast<std::size_t>(me)]) : receive_piece(group, i, kTagDirect);
    result = composite_sparse(result, part, group.op);
  }
  group.comm->finish_sends();
  return result;
}

}  // namespace vismo::detail
