// Merging two sparse images run by run: stretches where neither is active
// cost one run, where only one is active a copy, and only pixels active in
// both meet the operator.
#include <algorithm>
#include <string>

#include "vismo/detail/composite_operators.hpp"

namespace vismo::detail {
namespace {

// Walks the runs of one image.
class RunCursor {
 public:
  explicit RunCursor(const SparseImage& image) : runs_(image.runs()), pixels_(image.pixels().data()) { settle(); }

  bool active() const { return run_ % 2 == 1; }
  std::int64_t left() const { return left_; }
  const LayerPixel* pixels() const { return pixels_; }
  void advance(std::int64_t n) {
    left_ -= n;
    if (active()) pixels_ += n;
    settle();
  }

 private:
  // Skips to the next run with pixels left (zero-length runs occur).
  void settle() {
    while (left_ == 0 && run_ + 1 < runs_.size()) left_ = runs_[++run_];
  }
  const std::vector<std::uint32_t>& runs_;
  const LayerPixel* pixels_;
  std::size_t run_ = 0;
  std::int64_t left_ = runs_.empty() ? 0 : runs_[0];
};

template <class Op>
SparseImage merge(const SparseImage& front, const SparseImage& back, Op op) {
  SparseImage out(front.begin(), front.size());
  out.reserve_active(front.active_count() + back.active_count());  // the union is at most this
  RunCursor f(front), b(back);
  std::int64_t done = 0;
  while (done < front.size()) {
    const std::int64_t n = std::min(f.left(), b.left());
    if (n <= 0) break;  // only on inconsistent runs, caught below
    if (f.active() && b.active()) {
      LayerPixel* dst = out.append_active_slots(n);
      const LayerPixel* fp = f.pixels();
      const LayerPixel* bp = b.pixels();
      for (std::int64_t i = 0; i < n; ++i) dst[i] = op(fp[i], bp[i]);
    } else if (f.active()) {
      out.append_active(f.pixels(), n);
    } else if (b.active()) {
      out.append_active(b.pixels(), n);
    } else {
      out.append_inactive(n);
    }
    f.advance(n);
    b.advance(n);
    done += n;
  }
  if (out.filled() != out.size()) throw Error("composite_sparse: runs do not cover the image range");
  return out;
}

}  // namespace

SparseImage composite_sparse(const SparseImage& front, const SparseImage& back, CompositeOperator op) {
  if (front.begin() != back.begin() || front.size() != back.size())
    throw InvalidArgument("composite_sparse: ranges differ: [" + std::to_string(front.begin()) + ", " +
                          std::to_string(front.end()) + ") and [" + std::to_string(back.begin()) + ", " +
                          std::to_string(back.end()) + ")");
  if (op == CompositeOperator::depth) return merge(front, back, composite_depth);
  return merge(front, back, composite_over);
}

}  // namespace vismo::detail
