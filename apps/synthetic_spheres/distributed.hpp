// The process group synthetic_spheres runs in (MPI ranks when built with
// vismo::mpi, else one process), which subdomains each rank holds, and one
// frame rendered over the group.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "spheres.hpp"
#include "vismo/composite.hpp"

namespace vismo::spheres {

class ProcessGroup {
 public:
  /// Initialises MPI when the app was built with it (a lone process is a
  /// group of one).
  ProcessGroup(int& argc, char**& argv);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  Communicator& comm();
  int rank() const;
  int size() const;
  bool distributed() const { return size() > 1; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Subdomains [first, last) of rank `rank` of `ranks`: all P with one rank;
/// otherwise contiguous along x, P * r / ranks onwards (the spec's one
/// subdomain per rank when P equals the rank count).
std::pair<int, int> rank_subdomains(int P, int rank, int ranks);

/// Views of this rank's subdomains (every subdomain holds the same values).
std::vector<AnyField> rank_blocks(const ProcessGroup& group, const std::vector<float>& values, const Params& params);

/// This rank's subdomains held with disjoint ownership and `ghost` layers
/// (see DisjointBlock); their views are each block's view().
std::vector<DisjointBlock> rank_disjoint_blocks(const ProcessGroup& group, const Params& params, int ghost);

struct Frame {
  Image image;  ///< on rank 0 only when distributed
  RenderStats stats;
  std::optional<CompositeStats> composite;  ///< absent for one process
};

/// One image: render_blocks() in one process, render_distributed() across ranks.
Frame render_frame(ProcessGroup& group, const std::vector<AnyField>& blocks, const Scene& scene,
                   const CompositeOptions& options);

}  // namespace vismo::spheres
