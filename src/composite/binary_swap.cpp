// Binary swap with folding: pairs exchange halves of their image each round
// (log2 P rounds); for a rank count that is not a power of two, the first
// 2 * (P - P2) positions fold pairwise (odd into even) before the rounds,
// so every merge joins neighbours in visibility order.
#include "strategies.hpp"

namespace vismo::detail {

SparseImage binary_swap(const CompositeGroup& group, SparseImage local) {
  const int p = group.size();
  int p2 = 1;
  while (2 * p2 <= p) p2 *= 2;
  const int extra = p - p2;
  const int me = group.position;

  // Fold: odd positions below 2 * extra hand their whole image to the even
  // position in front of them and drop out with an empty share.
  if (me < 2 * extra) {
    if (me % 2 == 1) {
      send_piece(group, local, me - 1, kTagFold);
      group.comm->finish_sends();
      return SparseImage(0, 0);
    }
    local = composite_sparse(local, receive_piece(group, me + 1, kTagFold), group.op);
  }
  // Participants 0..p2-1 in order; position of participant j.
  const int j = me < 2 * extra ? me / 2 : me - extra;
  const auto position_of = [extra](int participant) {
    return participant < extra ? 2 * participant : participant + extra;
  };

  for (int bit = 1; bit < p2; bit <<= 1) {
    const int partner = j ^ bit;
    const bool keep_upper = (j & bit) != 0;
    std::vector<SparseImage> halves =
        split_sparse_image(local, even_cuts(local.begin(), local.end(), 2));
    send_piece(group, halves[keep_upper ? 0 : 1], position_of(partner), kTagSwap);
    SparseImage theirs = receive_piece(group, position_of(partner), kTagSwap);
    SparseImage& mine = halves[keep_upper ? 1 : 0];
    // The lower participant holds the images in front.
    local = j < partner ? composite_sparse(mine, theirs, group.op) : composite_sparse(theirs, mine, group.op);
    group.comm->finish_sends();
  }
  return local;
}

}  // namespace vismo::detail
