// Per-image counters and stage timings, as the paper reports them (section 3.2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vismo/walk_counters.hpp"

namespace vismo {

/// Wall-clock seconds of each stage of one image. Stages that run on worker
/// threads (ray queue, ray casting, compaction) are the per-thread busy time
/// averaged over the threads, so that the stages add up to about the total.
struct StageTimes {
  double block_survey = 0;  ///< per-block value ranges (block tables)
  double ray_queue = 0;     ///< rays meeting each block: camera rays and slab tests
  double ray_casting = 0;   ///< marching, sampling, hit refinement, shading (excludes compaction)
  double compaction = 0;    ///< removing finished rays from batches and refilling them
  double compositing = 0;   ///< blending blocks and ranks, and the background
  double output = 0;        ///< image encoding and writing
  /// Opaque slices: value ranges when not given, ray-plane set-up, sampling,
  /// colouring and blending under what was marched (no marching of its own).
  double slices = 0;
  /// The automatic volume step: the volume field's longest gradient over
  /// the values its transfer function shows and, shaded, its normals' turn
  /// (0 with a step given).
  double volume_gradient = 0;
  /// Ghost layers fetched for blocks of disjoint ownership that lack them
  /// (RenderOptions::fetch_ghost_layers): the copies and the messages.
  double ghost_layers = 0;
};

struct RenderStats {
  StageTimes stages;
  double total = 0;               ///< seconds for the whole image
  std::uint64_t pixels = 0;       ///< pixels of the image
  std::uint64_t rays_queued = 0;  ///< rays that met a block (summed over blocks)
  std::uint64_t batch_steps = 0;  ///< kernel steps over a batch
  std::uint64_t lane_steps = 0;   ///< live lanes summed over batch steps
  std::uint64_t samples = 0;      ///< trilinear samples taken while marching
  std::uint64_t hits = 0;         ///< isosurface crossings resolved
  /// The batched searches for a ray's next run of active macro cells: the
  /// ray queue's first runs and the isosurface kernel's restarts (the exact
  /// mode and the mixed-scene kernel search lane by lane, uncounted). Their
  /// vector and lane steps are 0 in a build without Highway, whose search is
  /// the scalar reference; with Highway every backend uses the SIMD search.
  WalkCounters walk;
  /// Nodes fetched into the ghost layers of blocks that lacked them
  /// (RenderOptions::fetch_ghost_layers), summed over ranks.
  std::uint64_t ghost_nodes_fetched = 0;
  std::uint64_t slice_pixels = 0; ///< pixels showing an opaque slice point this rank owns
  int batch_size = 0;
  /// The step the rays marched, in voxels: RenderOptions::volume_step for a
  /// volume without isosurfaces (chosen by the frame when automatic), else
  /// RenderOptions::step.
  float step = 0;
  /// The longest step through a volume, in voxels: `step` for a volume
  /// alone; in a scene whose isosurfaces set `step`, the volume step
  /// (chosen by the frame when automatic) taken where only the volume can
  /// change the image, at least `step` (0 without a volume).
  float volume_step = 0;
  /// The macro cells' edge the blocks were surveyed with, in grid cells
  /// (RenderOptions::block_size, chosen per block when automatic): the
  /// largest of any block (and rank); 0 when nothing marches.
  int block_size = 0;
  /// Worker threads the render ran on (the most of any rank when distributed).
  int threads = 0;
  /// Worker threads each rank's render ran on, by rank (one entry for one
  /// process): `RenderOptions::threads`, or with 0 the cores the rank's CPU
  /// affinity mask allows, which is 1 under OpenMPI's default binding of a
  /// rank to one core (docs/compositing.md, "Threads per rank").
  std::vector<int> threads_per_rank;
  int ranks = 1;
  int blocks = 0;
  std::string backend;
  std::string simd_target;

  /// The paper's "average vector length": live lanes per batch step.
  double avg_live_lanes() const {
    return batch_steps == 0 ? 0.0 : static_cast<double>(lane_steps) / static_cast<double>(batch_steps);
  }
};

}  // namespace vismo
