// MPI for synthetic_spheres when it was built with vismo::mpi
// (VISMO_SPHERES_WITH_MPI), a single process otherwise.
#include "distributed.hpp"

#if defined(VISMO_SPHERES_WITH_MPI)
#include "vismo/mpi/communicator.hpp"
#endif

namespace vismo::spheres {

struct ProcessGroup::Impl {
#if defined(VISMO_SPHERES_WITH_MPI)
  Impl(int& argc, char**& argv) : session(argc, argv), world(MPI_COMM_WORLD) {}
  MpiSession session;
  MpiCommunicator world;
  Communicator& comm() { return world; }
#else
  Impl(int&, char**&) {}
  SerialCommunicator serial;
  Communicator& comm() { return serial; }
#endif
};

ProcessGroup::ProcessGroup(int& argc, char**& argv) : impl_(std::make_unique<Impl>(argc, argv)) {}
ProcessGroup::~ProcessGroup() = default;
Communicator& ProcessGroup::comm() { return impl_->comm(); }
int ProcessGroup::rank() const { return impl_->comm().rank(); }
int ProcessGroup::size() const { return impl_->comm().size(); }

std::pair<int, int> rank_subdomains(int P, int rank, int ranks) {
  if (ranks <= 1) return {0, P};
  const auto first = [&](int r) { return static_cast<int>(static_cast<long long>(P) * r / ranks); };
  return {first(rank), first(rank + 1)};
}

std::vector<AnyField> rank_blocks(const ProcessGroup& group, const std::vector<float>& values, const Params& params) {
  const auto [first, last] = rank_subdomains(params.P, group.rank(), group.size());
  std::vector<AnyField> blocks;
  for (int r = first; r < last; ++r) blocks.emplace_back(subdomain_view(values, params, r));
  return blocks;
}

std::vector<DisjointBlock> rank_disjoint_blocks(const ProcessGroup& group, const Params& params, int ghost) {
  const auto [first, last] = rank_subdomains(params.P, group.rank(), group.size());
  std::vector<DisjointBlock> blocks;
  for (int r = first; r < last; ++r) blocks.push_back(make_disjoint_block(params, r, ghost));
  return blocks;
}

Frame render_frame(ProcessGroup& group, const std::vector<AnyField>& blocks, const Scene& scene,
                   const CompositeOptions& options) {
  if (!group.distributed()) {
    RenderResult r = render_blocks(blocks, scene);
    return Frame{std::move(r.image), r.stats, std::nullopt};
  }
  DistributedRenderResult r = render_distributed(group.comm(), blocks, scene, options);
  return Frame{std::move(r.image), r.stats, r.composite};
}

}  // namespace vismo::spheres
