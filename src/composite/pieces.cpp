// Sending and receiving image pieces between positions, and dividing pixel
// ranges, for every strategy.
#include <string>

#include "strategies.hpp"

namespace vismo::detail {

void send_piece(const CompositeGroup& group, const SparseImage& piece, int to_position, int tag) {
  ByteBuffer message = serialize_sparse_image(piece);
  if (group.stats != nullptr) {
    group.stats->bytes_sent += message.size();
    group.stats->messages_sent += 1;
    group.stats->active_pixels_sent += piece.active_count();
  }
  group.comm->start_send(std::move(message), group.rank_at[static_cast<std::size_t>(to_position)], tag);
}

SparseImage receive_piece(const CompositeGroup& group, int from_position, int tag) {
  const int rank = group.rank_at[static_cast<std::size_t>(from_position)];
  try {
    return deserialize_sparse_image(group.comm->receive(rank, tag));
  } catch (const Error& e) {
    throw Error(std::string("compositing: from rank ") + std::to_string(rank) + ": " + e.what());
  }
}

std::vector<std::int64_t> even_cuts(std::int64_t begin, std::int64_t end, int parts) {
  std::vector<std::int64_t> cuts;
  const std::int64_t n = end - begin;
  for (int i = 1; i < parts; ++i) cuts.push_back(begin + n * i / parts);
  return cuts;
}

bool rect_touches_range(PixelRect rect, int region_width, std::int64_t begin, std::int64_t end) {
  if (rect.empty() || end <= begin) return false;
  const std::int64_t first_row = begin / region_width, last_row = (end - 1) / region_width;
  return rect.y0 <= last_row && rect.y1 > first_row;
}

}  // namespace vismo::detail
