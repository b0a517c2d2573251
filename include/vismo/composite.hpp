// Distributed rendering: every rank ray-casts its blocks into a layer, the
// layers are composited across ranks (IceT-style strategies over sparse
// images) and the final image is gathered. MPI-free: it runs on any
// vismo::Communicator (vismo::MpiCommunicator from target vismo::mpi).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/communicator.hpp"
#include "vismo/detail/composite_operators.hpp"
#include "vismo/field.hpp"
#include "vismo/field_set.hpp"
#include "vismo/image.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo {

using detail::CompositeOperator;
using detail::PixelRect;

/// How the layers travel between ranks (docs/compositing.md compares them).
enum class CompositeStrategy {
  /// The measured default for this rank count (see default_composite_strategy).
  automatic,
  /// Pairs exchange half their image each round; with a rank count that is
  /// not a power of two the extra ranks first fold their image into a
  /// neighbour in visibility order.
  binary_swap,
  /// Rounds of groups of about radix_k ranks (the factors of the rank
  /// count); each member receives one k-th of the image from the others.
  radix_k,
  /// One round: each rank owns 1/P of the image and receives it from every
  /// rank whose screen rectangle overlaps it.
  direct_send,
};

/// Which operator merges the layers.
enum class CompositeMode {
  /// depth when every isosurface and slice is opaque (opacity 1) and there
  /// is no volume, else ordered_over.
  automatic,
  /// Nearest depth: exact for opaque content, any assignment of blocks to ranks.
  depth,
  /// Premultiplied "over" in visibility order of the ranks' bounding boxes;
  /// needs the boxes of ranks to be disjoint (each rank's blocks forming a
  /// box, as in a Cartesian decomposition).
  ordered_over,
};

struct CompositeOptions {
  CompositeStrategy strategy = CompositeStrategy::automatic;
  CompositeMode mode = CompositeMode::automatic;
  /// Group size radix-k aims for; the actual factors divide the rank count. [2, 64].
  int radix_k = 4;
  /// Deliver the final image to every rank, not only rank 0.
  bool image_on_every_rank = false;
  /// The rank that receives the final image (and writes scene.output), so
  /// that the images of one step can be finished on different ranks.
  /// [0, ranks).
  int image_rank = 0;
};

/// What compositing did on this rank.
struct CompositeStats {
  CompositeStrategy strategy = CompositeStrategy::automatic;  ///< the strategy that ran
  CompositeOperator op = CompositeOperator::depth;            ///< the operator that ran
  double seconds = 0;                  ///< wall time of composite_layers on this rank
  double exchange_seconds = 0;         ///< ... of which the strategy's rounds
  double gather_seconds = 0;           ///< ... of which the final gather and decoding
  std::uint64_t bytes_sent = 0;        ///< message bytes this rank sent
  std::uint64_t gather_bytes_sent = 0; ///< ... of which its share in the final gather
  std::uint64_t messages_sent = 0;
  std::uint64_t active_pixels_sent = 0;
  PixelRect region;                    ///< union of every rank's screen rectangle
};

/// One rank's contribution: its layer (render_local's image: premultiplied
/// RGBA + depth, not flattened) and where it can show anything. A rank with
/// no data passes an empty layer (width 0), no bounds and no box.
struct LayerContribution {
  Image layer;
  /// Screen rectangle outside which every pixel of the layer is empty.
  PixelRect bounds;
  /// World box of the rank's data; needed by ordered_over.
  std::optional<Box3> box;
};

/// The strategy composite_layers() uses for `automatic` with this many ranks.
CompositeStrategy default_composite_strategy(int ranks);

/// Composites every rank's layer into one width x height image (collective:
/// every rank calls it with the same camera, size, operator and options).
/// Returns the layer (not flattened) on options.image_rank, and on every rank when
/// options.image_on_every_rank; an empty Image elsewhere. With `over` the
/// ranks are ordered front to back by visibility_order of their boxes.
/// Throws InvalidArgument on every rank (from data every rank has) when
/// `over` meets overlapping rank boxes.
Image composite_layers(Communicator& comm, LayerContribution mine, const Camera& camera, int width, int height,
                       CompositeOperator op, const CompositeOptions& options, CompositeStats* stats = nullptr);

/// A distributed render's image and statistics.
struct DistributedRenderResult : RenderResult {
  CompositeStats composite;
};

/// The distributed form of render_blocks(), collective over `comm`: resolves
/// level statistics over every rank's blocks, renders this rank's `blocks`
/// (none is fine), composites, and flattens the image onto the background
/// on options.image_rank (every rank with image_on_every_rank), where it is
/// returned; that rank writes scene.output. Every rank must pass the same scene and
/// options. When anything fails on any rank, every rank throws the same
/// vismo::Error naming the failing rank; no rank is left waiting.
/// stats: render stages are the maximum over ranks, counters the sums.
DistributedRenderResult render_distributed(Communicator& comm, const std::vector<AnyField>& blocks,
                                           const Scene& scene, const CompositeOptions& options = {});
/// The same with several fields per block, which scene elements pick by
/// name (slices colour by any field). Slices exist in the union of every
/// rank's block boxes; a slice point belongs to the first box holding it in
/// rank order, then block order. Slices without a range take their field's
/// extrema over every rank.
DistributedRenderResult render_distributed(Communicator& comm, const std::vector<FieldSet>& blocks,
                                           const Scene& scene, const CompositeOptions& options = {});

/// Compositing keeps its image-sized buffers for the next frame (up to
/// 512 MiB per process; faulting in fresh pages costs more than compositing).
/// This frees them, e.g. between rarely taken images.
void release_composite_buffers();

/// Names as used by the apps' --composite flag: "auto", "binary-swap", "radix-k", "direct-send".
const char* composite_strategy_name(CompositeStrategy strategy);
/// Throws InvalidArgument for an unknown name.
CompositeStrategy parse_composite_strategy(const std::string& name);
const char* composite_operator_name(CompositeOperator op);

}  // namespace vismo
