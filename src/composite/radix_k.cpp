// Radix-k: the rank count is factored into k_1 * k_2 * ...; in round i
// groups of k_i positions (those differing only in digit i of their
// position) each split their current piece into k_i parts and every member
// gathers and composites one part. Any rank count works without folding;
// k = 2 everywhere is binary swap, a single k = P is direct send.
#include <algorithm>

#include "strategies.hpp"

namespace vismo::detail {

std::vector<int> radix_k_factors(int ranks, int target_k) {
  std::vector<int> factors;
  int rest = ranks;
  while (rest > 1) {
    // The largest divisor not above the target; a rest with no divisor in
    // [2, target] takes its smallest prime factor (above the target).
    int pick = 0;
    for (int d = std::min(target_k, rest); d >= 2; --d)
      if (rest % d == 0) {
        pick = d;
        break;
      }
    if (pick == 0)
      for (int d = target_k + 1; d <= rest; ++d)
        if (rest % d == 0) {
          pick = d;
          break;
        }
    factors.push_back(pick);
    rest /= pick;
  }
  return factors;
}

SparseImage radix_k(const CompositeGroup& group, SparseImage local, int target_k) {
  const int me = group.position;
  int stride = 1;
  for (int k : radix_k_factors(group.size(), target_k)) {
    const int digit = (me / stride) % k;
    const int first = me - digit * stride;  // position of member 0 of my group
    std::vector<SparseImage> parts = split_sparse_image(local, even_cuts(local.begin(), local.end(), k));
    for (int i = 0; i < k; ++i)
      if (i != digit) send_piece(group, parts[static_cast<std::size_t>(i)], first + i * stride, kTagRadixK);
    // Members in digit order are front to back: composite as they come in order.
    SparseImage result;
    for (int i = 0; i < k; ++i) {
      SparseImage part = i == digit ? std::move(parts[static_cast<std::size_t>(digit)])
                                    : receive_piece(group, first + i * stride, kTagRadixK);
      result = i == 0 ? std::move(part) : composite_sparse(result, part, group.op);
    }
    local = std::move(result);
    group.comm->finish_sends();
    stride *= k;
  }
  return local;
}

}  // namespace vismo::detail
