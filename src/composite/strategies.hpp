// What every compositing strategy gets and returns, shared by the one file
// per strategy (binary_swap.cpp, radix_k.cpp, direct_send.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/composite.hpp"
#include "vismo/detail/sparse_image.hpp"

namespace vismo::detail {

/// The ranks of one compositing, in order: position 0 is the front.
struct CompositeGroup {
  Communicator* comm = nullptr;
  std::vector<int> rank_at;  ///< rank of each position
  int position = 0;          ///< this rank's position
  CompositeOperator op = CompositeOperator::depth;
  std::int64_t pixels = 0;                  ///< pixels of the compositing region
  int region_width = 1;                     ///< its width, to map pixel ranges to rows
  std::vector<PixelRect> bounds_at;         ///< each position's screen rectangle, region coordinates
  CompositeStats* stats = nullptr;

  int size() const { return static_cast<int>(rank_at.size()); }
};

/// Each strategy takes this rank's layer as a sparse image over the whole
/// region [0, pixels) and returns its share of the finished image: a range
/// of the region fully composited over every rank (possibly empty). The
/// shares of all ranks partition the region.
SparseImage binary_swap(const CompositeGroup& group, SparseImage local);
SparseImage radix_k(const CompositeGroup& group, SparseImage local, int target_k);
SparseImage direct_send(const CompositeGroup& group, SparseImage local);

/// The factors radix-k uses for `ranks` aiming at groups of `target_k`.
std::vector<int> radix_k_factors(int ranks, int target_k);

/// Helpers the strategies share.
void send_piece(const CompositeGroup& group, const SparseImage& piece, int to_position, int tag);
SparseImage receive_piece(const CompositeGroup& group, int from_position, int tag);
/// Cut points dividing [begin, end) into `parts` near-equal ranges.
std::vector<std::int64_t> even_cuts(std::int64_t begin, std::int64_t end, int parts);
/// Whether a rank's screen rectangle (region coordinates) can touch the
/// region pixels [begin, end): rows overlap (conservative).
bool rect_touches_range(PixelRect rect, int region_width, std::int64_t begin, std::int64_t end);

// Message tags, one per kind of message so that rounds never mix.
inline constexpr int kTagFold = 101;
inline constexpr int kTagSwap = 102;
inline constexpr int kTagRadixK = 103;
inline constexpr int kTagDirect = 104;

}  // namespace vismo::detail
