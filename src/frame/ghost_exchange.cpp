// The completion of every rank's blocks (frame/ghost_layers.hpp): the ranks
// gather each other's extents, plan alike, and send each other only the
// owned nodes the plan's pieces take, one message per pair of ranks.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "frame/agree.hpp"
#include "frame/ghost_copy.hpp"
#include "frame/ghost_layers.hpp"
#include "frame/plan.hpp"
#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// Distinct from the compositing strategies' tags (composite/strategies.hpp).
constexpr int kTagGhostLayers = 111;

void put_extent(ByteWriter& out, const GhostExtent& e) {
  out.put<std::uint32_t>(e.block);
  out.put<std::uint32_t>(e.field);
  out.put_string(e.name);
  out.put<std::uint8_t>(e.is_double ? 1 : 0);
  for (int a = 0; a < 3; ++a) {
    out.put(e.first[a]);
    out.put(e.owned[a]);
    out.put(e.global[a]);
    out.put<std::uint8_t>(e.periodic[a] ? 1 : 0);
    out.put<std::int32_t>(e.below[a]);
    out.put<std::int32_t>(e.above[a]);
  }
}

GhostExtent get_extent(ByteReader& in, int rank) {
  GhostExtent e;
  e.rank = rank;
  e.block = in.get<std::uint32_t>();
  e.field = in.get<std::uint32_t>();
  e.name = in.get_string();
  e.is_double = in.get<std::uint8_t>() != 0;
  for (int a = 0; a < 3; ++a) {
    e.first[a] = in.get<std::int64_t>();
    e.owned[a] = in.get<std::int64_t>();
    e.global[a] = in.get<std::int64_t>();
    e.periodic[a] = in.get<std::uint8_t>() != 0;
    e.below[a] = in.get<std::int32_t>();
    e.above[a] = in.get<std::int32_t>();
  }
  return e;
}

// Every rank's extents in rank order; InvalidArgument on every rank alike
// when the ranks' `fetch` differ.
std::vector<GhostExtent> gather_extents(Communicator& comm, const std::vector<FieldSet>& blocks,
                                        const std::vector<std::string>& fields, bool fetch) {
  ByteWriter out;
  std::string error;
  try {
    out.put<std::uint8_t>(fetch ? 1 : 0);
    const std::vector<GhostExtent> mine = fetch ? ghost_extents(blocks, fields, comm.rank()) : std::vector<GhostExtent>{};
    out.put<std::uint64_t>(mine.size());
    for (const GhostExtent& e : mine) put_extent(out, e);
  } catch (...) {
    error = what_of(std::current_exception());
  }
  const std::vector<ByteBuffer> all = agree_and_gather(comm, error, out.take());
  std::vector<GhostExtent> extents;
  std::string on, off;
  for (int r = 0; r < static_cast<int>(all.size()); ++r) {
    ByteReader in(all[static_cast<std::size_t>(r)], "ghost layer extents");
    (in.get<std::uint8_t>() != 0 ? on : off) += (on.empty() && off.empty() ? "" : ", ") + std::to_string(r);
    const std::uint64_t n = in.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) extents.push_back(get_extent(in, r));
  }
  if (!on.empty() && !off.empty())
    throw InvalidArgument("render_distributed: options.fetch_ghost_layers is on for rank(s) " + on +
                          " and off for rank(s) " + off + "; every rank must pass the same scene");
  return extents;
}

// Rank `me`'s message to each rank whose targets take nodes it owns (none
// for the others): the pieces' values in plan order.
std::vector<std::optional<ByteBuffer>> outgoing_messages(const GhostPlan& plan, const std::vector<GhostExtent>& extents,
                                                         const std::vector<FieldSet>& blocks, int me, int ranks) {
  std::vector<std::optional<ByteWriter>> writers(static_cast<std::size_t>(ranks));
  for (const GhostPiece& p : plan.pieces) {
    const GhostExtent &target = extents[p.target], &owner = extents[p.owner];
    if (owner.rank != me || target.rank == me) continue;
    std::optional<ByteWriter>& writer = writers[static_cast<std::size_t>(target.rank)];
    if (!writer) writer.emplace();
    pack_piece(p, blocks[owner.block][owner.field], owner, *writer);
  }
  std::vector<std::optional<ByteBuffer>> messages(writers.size());
  for (std::size_t r = 0; r < writers.size(); ++r)
    if (writers[r]) messages[r] = writers[r]->take();
  return messages;
}

}  // namespace

CompletedBlocks complete_ghost_layers(Communicator& comm, const std::vector<FieldSet>& blocks,
                                      const std::vector<std::string>& fields, bool fetch, int threads) {
  if (comm.size() == 1) return complete_ghost_layers(blocks, fetch ? fields : std::vector<std::string>{}, threads);
  const FrameClock::time_point start = FrameClock::now();
  CompletedBlocks out{blocks, {}, 0, 0};
  const std::vector<GhostExtent> extents = gather_extents(comm, blocks, fields, fetch);
  const GhostPlan plan = plan_ghost_layers(extents);
  if (plan.targets.empty()) return out;
  const int me = comm.rank();
  // This rank's copies, filled from its own blocks, and its messages,
  // before any rank sends: memory that cannot be had fails every rank here.
  std::optional<RankCompletion> copies;
  std::vector<std::optional<ByteBuffer>> messages;
  std::string error;
  try {
    copies.emplace(plan, extents, blocks, me);
    messages = outgoing_messages(plan, extents, blocks, me, comm.size());
  } catch (...) {
    error = what_of(std::current_exception());
  }
  agree_and_gather(comm, error, {});
  for (int to = 0; to < comm.size(); ++to) {
    std::optional<ByteBuffer>& message = messages[static_cast<std::size_t>(to)];
    if (message) comm.start_send(std::move(*message), to, kTagGhostLayers);
  }
  for (int from = 0; from < comm.size(); ++from) {
    if (from == me) continue;
    std::optional<ByteBuffer> message;
    std::optional<ByteReader> in;
    for (const GhostPiece& p : plan.pieces) {
      const GhostExtent &target = extents[p.target], &owner = extents[p.owner];
      if (target.rank != me || owner.rank != from) continue;
      if (!message) {
        message = comm.receive(from, kTagGhostLayers);
        in.emplace(*message, "ghost layers");
      }
      copies->fill_from(p, *in, owner.is_double);
    }
  }
  comm.finish_sends();
  copies->finish(resolve_thread_count(threads), out);
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace vismo::detail
