// HighwayLaneOps: the kernels' lane operations (the names of ScalarLaneOps)
// over one Highway vector of the current target, re-included per target.
#if defined(VISMO_BACKENDS_HIGHWAY_LANE_OPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISMO_BACKENDS_HIGHWAY_LANE_OPS_INL_H_
#undef VISMO_BACKENDS_HIGHWAY_LANE_OPS_INL_H_
#else
#define VISMO_BACKENDS_HIGHWAY_LANE_OPS_INL_H_
#endif

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "backends/highway/compaction-inl.h"
#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/ray_batch.hpp"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// How float fields with contiguous x fetch a cell's 8 corners. Corners 2p
// and 2p + 1 are x-neighbours, adjacent in memory: one 64-bit element per
// pair and lane instead of two floats. The default per target is the
// fastest measured (docs/performance.md, "Corner fetch"); defining
// VISMO_HWY_CORNER_FETCH overrides it for such measurements.
#ifndef VISMO_HWY_CORNER_GATHERS
#define VISMO_HWY_CORNER_GATHERS 1  // one GatherIndex per corner
#define VISMO_HWY_PAIR_GATHERS 2    // one 64-bit GatherOffset per pair
#define VISMO_HWY_PAIR_LOADS 3      // one scalar 64-bit load per pair and lane
#endif
#undef VISMO_HWY_FLOAT_CORNERS
#if HWY_TARGET == HWY_SCALAR  // one float per vector: a pair does not fit
#define VISMO_HWY_FLOAT_CORNERS VISMO_HWY_CORNER_GATHERS
#elif defined(VISMO_HWY_CORNER_FETCH)
#define VISMO_HWY_FLOAT_CORNERS VISMO_HWY_CORNER_FETCH
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
// AVX2 and AVX-512 gathers issue slower here than the plain loads they
// stand for; on SSE4 pair loads and Highway's emulated gathers tie.
#define VISMO_HWY_FLOAT_CORNERS VISMO_HWY_PAIR_LOADS
#else
#define VISMO_HWY_FLOAT_CORNERS VISMO_HWY_CORNER_GATHERS
#endif

struct HighwayLaneOps {
  using DF = hn::ScalableTag<float>;
  using DI = hn::RebindToSigned<DF>;
  static constexpr std::size_t kLanes = hn::MaxLanes(DF());
  static_assert(::vismo::detail::kMaxSimdLanes % kLanes == 0, "batch padding must hold whole vectors");

  using F = hn::Vec<DF>;
  using I = hn::Vec<DI>;
  using M = hn::Mask<DF>;

  /// Whether mul_add rounds once (x86: AVX2 and AVX-512 have FMA), which
  /// tests must know to reproduce it bit for bit with scalar code.
  static constexpr bool kFusedMulAdd = HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2;

  // Unaligned loads and stores: batch arrays are aligned, but callers such
  // as tests need not be, and on current x86 they cost the same.
  static HWY_INLINE F load(const float* p) { return hn::LoadU(DF(), p); }
  static HWY_INLINE I load(const std::int32_t* p) { return hn::LoadU(DI(), p); }
  static HWY_INLINE void store(F v, float* p) { hn::StoreU(v, DF(), p); }
  static HWY_INLINE void store(I v, std::int32_t* p) { hn::StoreU(v, DI(), p); }
  static HWY_INLINE F set(float v) { return hn::Set(DF(), v); }
  static HWY_INLINE I set_int(std::int32_t v) { return hn::Set(DI(), v); }

  static HWY_INLINE F mul_add(F a, F b, F c) { return hn::MulAdd(a, b, c); }
  static HWY_INLINE F min(F a, F b) { return hn::Min(a, b); }
  static HWY_INLINE F max(F a, F b) { return hn::Max(a, b); }
  static HWY_INLINE F floor(F a) { return hn::Floor(a); }
  static HWY_INLINE F abs(F a) { return hn::Abs(a); }
  static HWY_INLINE F sqrt(F a) { return hn::Sqrt(a); }
  /// exp(a) - 1, accurate near 0 (Highway's contrib math: about 4 ULP).
  static HWY_INLINE F expm1(F a) { return hn::Expm1(DF(), a); }
  static HWY_INLINE I to_int(F a) { return hn::ConvertTo(DI(), a); }

  static HWY_INLINE M lt(F a, F b) { return a < b; }
  static HWY_INLINE M le(F a, F b) { return a <= b; }
  static HWY_INLINE M gt(F a, F b) { return a > b; }
  static HWY_INLINE M ge(F a, F b) { return a >= b; }
  static HWY_INLINE M ne(F a, F b) { return a != b; }
  /// Lanes whose magnitude is at most `bound` (>= 0), compared as the
  /// bits of |v| (a mask of the sign bit): NaN and infinity are not, and
  /// nothing raises.
  static HWY_INLINE M within_magnitude(F v, float bound) {
    const DI di;
    return hn::RebindMask(DF(), hn::Not(hn::Gt(hn::BitCast(di, hn::Abs(v)), hn::BitCast(di, hn::Set(DF(), bound)))));
  }
  static HWY_INLINE M mask_and(M a, M b) { return hn::And(a, b); }
  static HWY_INLINE M mask_or(M a, M b) { return hn::Or(a, b); }
  static HWY_INLINE M mask_not(M a) { return hn::Not(a); }
  static HWY_INLINE M mask_false() { return hn::FirstN(DF(), 0); }
  static HWY_INLINE M first_n(std::size_t n) { return hn::FirstN(DF(), n); }
  static HWY_INLINE std::size_t count_true(M m) { return hn::CountTrue(DF(), m); }
  /// 1 where set, 0 elsewhere: the same flags the scalar backend stores.
  static HWY_INLINE void store_mask(M m, std::int32_t* p) {
    hn::StoreU(hn::IfThenElseZero(hn::RebindMask(DI(), m), hn::Set(DI(), 1)), DI(), p);
  }
  /// Writes first_index + k for each lane k set in m, ascending, to out and
  /// returns how many: the event list of the block-skipping kernel. May
  /// write all kLanes entries (CompressStore), which the padded list absorbs.
  /// Compressed in a register and stored whole (the contract allows kLanes
  /// entries): AVX-512's compressing store to memory is microcoded on AMD
  /// cores, and Highway's Iota fills a stack buffer lane by lane, which the
  /// vector load then waits for.
  static HWY_INLINE std::size_t store_lane_indices(M m, std::int32_t first_index, std::int32_t* out) {
    const DI di;
    alignas(64) static constexpr std::int32_t kLaneNumbers[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    static_assert(kLanes <= 16, "lane numbers for up to 16 lanes");
    const auto mask = hn::RebindMask(di, m);
    hn::StoreU(hn::Compress(hn::Load(di, kLaneNumbers) + hn::Set(di, first_index), mask), di, out);
    return hn::CountTrue(di, mask);
  }
  static HWY_INLINE F select(M m, F yes, F no) { return hn::IfThenElse(m, yes, no); }

  static HWY_INLINE F gather(const float* base, I index) { return hn::GatherIndex(DF(), base, index); }

  /// Doubles are gathered half a vector at a time (a vector holds half as
  /// many) and rounded to float, as the scalar backend's static_cast does.
  static HWY_INLINE F gather(const double* base, I index) {
#if HWY_TARGET == HWY_SCALAR
    const hn::Rebind<double, DF> dd;
    const hn::Rebind<std::int64_t, DF> di64;
    return hn::DemoteTo(DF(), hn::GatherIndex(dd, base, hn::PromoteTo(di64, index)));
#else
    const hn::Half<DF> dfh;
    const hn::Half<DI> dih;
    const hn::Rebind<double, decltype(dfh)> dd;
    const hn::Rebind<std::int64_t, decltype(dfh)> di64;
    const auto lo = hn::GatherIndex(dd, base, hn::PromoteTo(di64, hn::LowerHalf(dih, index)));
    const auto hi = hn::GatherIndex(dd, base, hn::PromoteTo(di64, hn::UpperHalf(dih, index)));
    return hn::Combine(DF(), hn::DemoteTo(dfh, hi), hn::DemoteTo(dfh, lo));
#endif
  }

  template <class T>
  static HWY_INLINE void gather_each_corner(const ::vismo::detail::GridAccess<T>& g, I index, F (&corner)[8]) {
    for (int c = 0; c < 8; ++c) corner[c] = gather(g.corner[c], index);
  }
  template <class T>
  static HWY_INLINE void gather_corners(const ::vismo::detail::GridAccess<T>& g, I index, F (&corner)[8]) {
    gather_each_corner(g, index, corner);
  }

#if VISMO_HWY_FLOAT_CORNERS != VISMO_HWY_CORNER_GATHERS
  /// Float fields with x contiguous (corner 1 right after corner 0) fetch
  /// x-neighbour pairs; other layouts gather corner by corner.
  static HWY_INLINE void gather_corners(const ::vismo::detail::GridAccess<float>& g, I index, F (&corner)[8]) {
    if (g.sx != 1) {
      gather_each_corner(g, index, corner);
      return;
    }
    const DF df;
    F lo[4], hi[4];  // pair p of lanes [0, kLanes/2) and of the others, as 64-bit lanes
    fetch_pairs(g, index, lo, hi);
    for (int p = 0; p < 4; ++p) {
      // Little endian: the even float of a pair is corner 2p, the odd one 2p + 1.
      corner[2 * p] = hn::ConcatEven(df, hi[p], lo[p]);
      corner[2 * p + 1] = hn::ConcatOdd(df, hi[p], lo[p]);
    }
  }
#endif

#if VISMO_HWY_FLOAT_CORNERS == VISMO_HWY_PAIR_GATHERS
  static HWY_INLINE void fetch_pairs(const ::vismo::detail::GridAccess<float>& g, I index, F (&lo)[4], F (&hi)[4]) {
    const DF df;
    const hn::Half<DI> dih;
    const hn::Repartition<std::int64_t, DF> di64;
    // Byte offsets of each lane's pair, lanes [0, kLanes/2) and the rest.
    const auto offset_lo = hn::ShiftLeft<2>(hn::PromoteTo(di64, hn::LowerHalf(dih, index)));
    const auto offset_hi = hn::ShiftLeft<2>(hn::PromoteTo(di64, hn::UpperHalf(dih, index)));
    for (int p = 0; p < 4; ++p) {
      // Memory is read only by the gather, which addresses bytes.
      const auto* base = reinterpret_cast<const std::int64_t*>(g.corner[2 * p]);
      lo[p] = hn::BitCast(df, hn::GatherOffset(di64, base, offset_lo));
      hi[p] = hn::BitCast(df, hn::GatherOffset(di64, base, offset_hi));
    }
  }
#elif VISMO_HWY_FLOAT_CORNERS == VISMO_HWY_PAIR_LOADS
  static HWY_INLINE void fetch_pairs(const ::vismo::detail::GridAccess<float>& g, I index, F (&lo)[4], F (&hi)[4]) {
    const DF df;
    const hn::Repartition<std::uint64_t, DF> du64;
    alignas(64) std::int32_t offset[kLanes];
    hn::Store(index, DI(), offset);
    // 4 x kLanes scalar loads into a stack buffer, read back as vectors (g++
    // keeps it in registers: vmovq, vpinsrq, vinserti128).
    alignas(64) std::uint64_t pairs[4][kLanes];
    for (int p = 0; p < 4; ++p)
      for (std::size_t l = 0; l < kLanes; ++l) std::memcpy(&pairs[p][l], g.corner[2 * p] + offset[l], 8);
    for (int p = 0; p < 4; ++p) {
      lo[p] = hn::BitCast(df, hn::Load(du64, pairs[p]));
      hi[p] = hn::BitCast(df, hn::Load(du64, pairs[p] + kLanes / 2));
    }
  }
#endif

  /// Row `row` of a table of rows of 8 floats, as 4 pairs (ScalarLaneOps),
  /// in place of two gathers per pair: AVX-512 loads each lane's whole row
  /// and transposes; other vector targets load one 64-bit pair per lane
  /// (as the corner fetch above) and split it into even and odd floats.
  static HWY_INLINE void gather_row_pairs(const float* rows, I row, F (&even)[4], F (&odd)[4]) {
    const DF df;
#if HWY_TARGET == HWY_SCALAR
    const I first = hn::ShiftLeft<3>(row);
    for (int p = 0; p < 4; ++p) {
      even[p] = hn::GatherIndex(df, rows, first + hn::Set(DI(), 2 * p));
      odd[p] = hn::GatherIndex(df, rows, first + hn::Set(DI(), 2 * p + 1));
    }
#elif HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    // One 256-bit load per lane (lane m in the lower half of vector m, lane
    // m + 8 in its upper half), then an 8 x 8 transpose within each half,
    // all in registers.
    const hn::Half<DF> dh;
    const hn::Repartition<double, DF> dd;
    alignas(64) std::int32_t offset[kLanes];
    hn::Store(hn::ShiftLeft<3>(row), DI(), offset);
    F x[8];
    for (int m = 0; m < 8; ++m) x[m] = hn::Combine(df, hn::LoadU(dh, rows + offset[m + 8]), hn::LoadU(dh, rows + offset[m]));
    // Per 128-bit block: floats k of rows h..h+3 (lower half) and h+8..h+11.
    const auto pairs_lower = [&](F a, F b) { return hn::BitCast(df, hn::InterleaveLower(dd, hn::BitCast(dd, a), hn::BitCast(dd, b))); };
    const auto pairs_upper = [&](F a, F b) { return hn::BitCast(df, hn::InterleaveUpper(dd, hn::BitCast(dd, a), hn::BitCast(dd, b))); };
    __m512 u[8];
    for (int h = 0; h < 8; h += 4) {
      const F t0 = hn::InterleaveLower(df, x[h], x[h + 1]), t1 = hn::InterleaveUpper(df, x[h], x[h + 1]);
      const F t2 = hn::InterleaveLower(df, x[h + 2], x[h + 3]), t3 = hn::InterleaveUpper(df, x[h + 2], x[h + 3]);
      u[h] = pairs_lower(t0, t2).raw;      // floats 0 and 4 of rows h..h+3
      u[h + 1] = pairs_upper(t0, t2).raw;  // floats 1 and 5
      u[h + 2] = pairs_lower(t1, t3).raw;  // floats 2 and 6
      u[h + 3] = pairs_upper(t1, t3).raw;  // floats 3 and 7
    }
    const __m512i first_four = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
    const __m512i last_four = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
    F column[8];
    for (int c = 0; c < 4; ++c) {
      column[c] = F{_mm512_permutex2var_ps(u[c], first_four, u[c + 4])};
      column[c + 4] = F{_mm512_permutex2var_ps(u[c], last_four, u[c + 4])};
    }
    for (int p = 0; p < 4; ++p) {
      even[p] = column[2 * p];
      odd[p] = column[2 * p + 1];
    }
#else
    const hn::Repartition<std::uint64_t, DF> du64;
    alignas(64) std::int32_t offset[kLanes];
    hn::Store(hn::ShiftLeft<3>(row), DI(), offset);
    alignas(64) std::uint64_t pairs[4][kLanes];
    for (int p = 0; p < 4; ++p)
      for (std::size_t l = 0; l < kLanes; ++l) std::memcpy(&pairs[p][l], rows + offset[l] + 2 * p, 8);
    for (int p = 0; p < 4; ++p) {
      const F lo = hn::BitCast(df, hn::Load(du64, pairs[p]));
      const F hi = hn::BitCast(df, hn::Load(du64, pairs[p] + kLanes / 2));
      // Little endian: a pair's first float is the even one.
      even[p] = hn::ConcatEven(df, hi, lo);
      odd[p] = hn::ConcatOdd(df, hi, lo);
    }
#endif
  }

  template <class Batch>
  static HWY_INLINE std::size_t remove_finished(Batch& b) {
    return ::vismo::detail::HWY_NAMESPACE::remove_finished_lanes(b);
  }
};

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
