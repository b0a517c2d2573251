// The copy a completed block's field is re-held in (frame/ghost_layers.hpp):
// its own readable nodes and the pieces other blocks own, over the extent
// of the layers it holds once completed.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "composite/wire.hpp"
#include "vismo/detail/block_cache.hpp"
#include "frame/ghost_layers.hpp"

namespace vismo::detail {

class CompletedArray {
 public:
  /// Allocates the copy of `field` (its extent `extent`) with `target`'s layers.
  CompletedArray(const AnyField& field, const GhostExtent& extent, const GhostTarget& target);

  /// Fills the piece's nodes from `owner` (a block of this process, its
  /// extent `owner_extent`).
  void fill_from(const GhostPiece& piece, const AnyField& owner, const GhostExtent& owner_extent);
  /// The same from the owner's values in a message (pack_piece).
  void fill_from(const GhostPiece& piece, ByteReader& message, bool owner_double);

  /// Copies the field's own readable nodes over the pieces (where both hold
  /// a node, the caller's value stays), on `threads` threads, and returns
  /// the view of the copy.
  AnyField finish(int threads);
  std::shared_ptr<const void> storage() const;

 private:
  template <class V>
  void fill(const GhostPiece& piece, const V& read);

  AnyField field_;
  GhostExtent extent_;
  GhostTarget target_;
  std::int64_t base_[3] = {0, 0, 0};    // global index of the copy's element 0
  std::int64_t extent_nodes_[3] = {0, 0, 0};
  // Blocks of earlier frames, not zeroed: faulting in fresh pages for the
  // copy cost several times the copy itself.
  template <class T>
  using Values = std::vector<T, UninitializedCachedAllocator<T>>;
  std::variant<std::shared_ptr<Values<float>>, std::shared_ptr<Values<double>>> values_;
};

/// This rank's copies of a plan's targets, made and filled from the blocks
/// this rank holds; ghost_exchange.cpp fills the rest from messages.
class RankCompletion {
 public:
  /// Throws vismo::Error naming the field when a copy cannot be allocated.
  RankCompletion(const GhostPlan& plan, const std::vector<GhostExtent>& extents, const std::vector<FieldSet>& blocks,
                 int rank);
  /// Fills the piece of one of this rank's targets from its owner's values in a message.
  void fill_from(const GhostPiece& piece, ByteReader& message, bool owner_double);
  /// Re-holds each completed field of `out.blocks` as a view of its copy
  /// (copying its own nodes on `threads` threads) and adds the nodes fetched.
  void finish(int threads, CompletedBlocks& out);

 private:
  const GhostPlan& plan_;
  const std::vector<GhostExtent>& extents_;
  int rank_;
  std::vector<std::optional<CompletedArray>> arrays_;  // by extent: this rank's targets
  std::uint64_t fetched_ = 0;
};

/// Appends the owner's values of the piece to `out`, in the owner's type,
/// x fastest.
void pack_piece(const GhostPiece& piece, const AnyField& owner, const GhostExtent& owner_extent, ByteWriter& out);

}  // namespace vismo::detail
