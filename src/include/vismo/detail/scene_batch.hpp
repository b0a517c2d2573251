// SceneBatch<N>: RayBatch<N> plus the per-lane state of mixed scenes (several
// fields, the volume's latest sample, the next step length). The isosurface
// path keeps the plain RayBatch and its compaction cost.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/ray_batch.hpp"

namespace vismo::detail {

template <std::size_t N>
struct SceneBatch : RayBatch<N> {
  using Base = RayBatch<N>;
  static constexpr std::size_t kPadded = Base::kPadded;

  // --- marching state beyond RayBatch ---
  alignas(64) float next_dt[kPadded];  ///< world length of the lane's next step
  alignas(64) float f_more[kMaxSceneFields - 1][kPadded];  ///< fields 1.. at t (field 0 is RayBatch::f)
  /// The volume at one sample of every lane: extinction and (shaded)
  /// emitted colour and, pre-integrated, the running integrals of the
  /// transfer function at the sample's value and its shade (VolumePoint).
  struct VolumeSamples {
    alignas(64) float sigma[kPadded];
    alignas(64) float er[kPadded];
    alignas(64) float eg[kPadded];
    alignas(64) float eb[kPadded];
    alignas(64) float integral[4][kPadded];
    alignas(64) float shade[kPadded];
  };
  /// The volume at t (`prev`: at t_prev, transient like the other _prev
  /// arrays). Two buffers whose roles swap (swap_volume_samples) rather
  /// than a copy of every lane's sample per step.
  VolumeSamples& volume(bool prev) { return volume_samples_[latest_volume_ ^ (prev ? 1 : 0)]; }
  const VolumeSamples& volume(bool prev) const { return volume_samples_[latest_volume_ ^ (prev ? 1 : 0)]; }
  /// For a step that has written every lane's new sample into volume(true),
  /// over the one no longer needed: the new samples become those at t, the
  /// ones they replace those at t_prev. Every lane steps once per step, so
  /// a lane's two samples always sit in opposite buffers.
  void swap_volume_samples() { latest_volume_ ^= 1; }
  /// With near-miss checks: the t up to which the lane's grazes of
  /// isosurfaces are taken (-inf: none yet), so that the steps after a
  /// graze that search the same dip do not shade it again.
  alignas(64) float grazed_to[kPadded];
  /// In a lattice march (global_frame.hpp; SceneParams::lattice): the
  /// lane's lattice, t_k = fma(k, dt, lattice_c) clamped to [0, t_stop]
  /// (lattice_t), k = RayBatch::step_index; lattice_c in (-dt, 0] puts
  /// t_base + t_k on whole steps from the eye (shifted by the jitter), the
  /// points a block of its own frame samples, and t_0 on the domain entry.
  alignas(64) float lattice_c[kPadded];
  // --- transient: the same at t_prev, written by a step for its resolve ---
  alignas(64) float f_more_prev[kMaxSceneFields - 1][kPadded];
  /// In a lattice march: 1 where the step's segment is this block's to
  /// integrate (the high corner of its bounding box in the block's
  /// half-open region: kernels/volume.hpp, scene_step), else 0.
  alignas(64) float owned[kPadded];
  /// Lanes whose step only reached their run's end or turned opaque: the
  /// step's integration stands, the resolve finishes them or starts their
  /// next run (kernels/volume.hpp, scene_step). Ascending.
  alignas(64) std::int32_t run_end_lane[kPadded];
  std::size_t run_end_count = 0;

  /// Set by the marcher before refilling (SceneParams::jitter).
  bool jitter = false;
  /// Set by the marcher before refilling (SceneParams::preintegrated): only
  /// then are `integral` and `shade` read, and moved by compaction.
  bool preintegrated = false;
  /// Set by the marcher before refilling (any SceneParams::near_margin):
  /// only then is `grazed_to` read, and moved by compaction.
  bool near_misses = false;
  /// Set by the marcher before refilling (SceneParams::lattice): lanes step
  /// on the global lattice, and only then is `lattice_c` read, and moved by
  /// compaction.
  bool lattice = false;
  /// Set by the marcher before refilling (SceneParams::field_count): only
  /// fields below it are sampled, and only their f_more arrays are moved by
  /// compaction.
  int field_count = kMaxSceneFields;

  SceneBatch() { clear(); }

  void clear() {
    Base::clear();
    for_each_extra([](float* field) { std::fill(field, field + kPadded, 0.0f); });
    for (VolumeSamples& samples : volume_samples_) {
      for (auto* field : {samples.sigma, samples.er, samples.eg, samples.eb, samples.shade})
        std::fill(field, field + kPadded, 0.0f);
      for (auto& field : samples.integral) std::fill(field, field + kPadded, 0.0f);
    }
    latest_volume_ = 0;
    std::fill(owned, owned + kPadded, 0.0f);
    std::fill(run_end_lane, run_end_lane + kPadded, 0);
    run_end_count = 0;
    std::fill(grazed_to, grazed_to + kPadded, 0.0f);
    std::fill(lattice_c, lattice_c + kPadded, 0.0f);
    for (auto& field : f_more_prev) std::fill(field, field + kPadded, 0.0f);
  }

  /// RayBatch's arrays and this batch's persistent ones: compaction moves
  /// them all but the normal, which the scene kernels never set (it stays
  /// zero: write_lane hands zeros to a normals image), and the fields past
  /// field_count.
  template <class Visit>
  void for_each_field(Visit&& visit) {
    Base::for_each_field_but_normals(visit);
    for_each_extra(visit);
  }

  float* value(int field) { return field == 0 ? this->f : f_more[field - 1]; }
  const float* value(int field) const { return field == 0 ? this->f : f_more[field - 1]; }
  float* value_prev(int field) { return field == 0 ? this->f_prev : f_more_prev[field - 1]; }
  const float* value_prev(int field) const { return field == 0 ? this->f_prev : f_more_prev[field - 1]; }

  std::size_t remove_finished() { return remove_finished_lanes_of(*this); }

  /// RayBatch::refill, then each new lane starts on its first run's start.
  std::size_t refill(const RayQueue& queue, std::size_t& next) {
    const std::size_t first = this->size, from = next;
    const std::size_t taken = Base::refill(queue, next);
    for (std::size_t i = first; i < first + taken; ++i) {
      if (lattice) {
        lattice_c[i] = lattice_phase(i);
        this->step_index[i] = -std::numeric_limits<float>::infinity();  // no sample yet
      }
      restart(i, queue.t_start[from + (i - first)]);
      grazed_to[i] = -std::numeric_limits<float>::infinity();
    }
    return taken;
  }

  std::size_t compact(const RayQueue& queue, std::size_t& next) {
    remove_finished();
    return refill(queue, next);
  }

  /// Puts lane i at `t_start` with no sample yet: its next step samples
  /// there without moving (a zero-length segment), and the step after it
  /// reaches the next point of the ray's sampling lattice (world distances
  /// from the eye that are whole steps, shifted by the jitter), so that
  /// blocks and runs cut a ray without moving its samples.
  ///
  /// In a lattice march the lane goes on from the last lattice point at or
  /// before `t_start` (its next step samples there, a zero-length segment)
  /// or, where that is not past its latest sample (the two runs' lattice
  /// steps meet), marches on without a restart.
  void restart(std::size_t i, float t_start) {
    if (lattice) {
      const float k = lattice_index_at(i, t_start);
      if (k <= this->step_index[i]) return;
      this->step_index[i] = k - 1.0f;
    }
    this->t[i] = t_start;
    for (int k = 0; k < kMaxSceneFields; ++k) value(k)[i] = std::numeric_limits<float>::quiet_NaN();
    VolumeSamples& latest = volume(false);
    latest.sigma[i] = latest.er[i] = latest.eg[i] = latest.eb[i] = latest.shade[i] = 0.0f;
    for (auto& field : latest.integral) field[i] = 0.0f;
    if (lattice) return;
    next_dt[i] = static_cast<float>(first_step(i, static_cast<double>(this->t_base[i]) + t_start));
  }

  /// Lane i's lattice point k (lattice_c), as the kernel's steps compute it
  /// with fused multiply-adds.
  float lattice_t(std::size_t i, float k) const {
    return std::min(std::max(std::fma(k, this->dt[i], lattice_c[i]), 0.0f), this->t_stop[i]);
  }

 private:
  /// The world length from eye distance w to the ray's next lattice point
  /// of whole steps from the eye (shifted by the jitter): in (0, step], and
  /// a whole step rather than a thousandth of one.
  double first_step(std::size_t i, double w) const {
    const double step = this->dt[i];
    const double phase = jitter ? jitter_fraction(this->pixel[i]) : 0.0;
    double first = (std::floor(w / step - phase) + 1.0 + phase) * step - w;
    if (!(first > 1e-3 * step) || first > step) first = step;
    return first;
  }

  /// lattice_c of lane i: lattice point 1 is the first point of whole steps
  /// from the eye past the domain entry (t_base), as first_step puts it, so
  /// lattice point 0 (clamped to 0) is the entry. From the lane's queued
  /// fields alone, which every block computes alike.
  float lattice_phase(std::size_t i) const {
    return static_cast<float>(first_step(i, static_cast<double>(this->t_base[i])) - static_cast<double>(this->dt[i]));
  }

  /// The index of the last lattice point at or before `at` (at least 0).
  float lattice_index_at(std::size_t i, float at) const {
    float k = std::max(std::floor((at - lattice_c[i]) / this->dt[i]), 0.0f);
    while (k > 0.0f && lattice_t(i, k) > at) k -= 1.0f;
    return k;
  }

  template <class Visit>
  void for_each_extra(Visit&& visit) {
    visit(next_dt);
    for (int k = 1; k < field_count; ++k) visit(f_more[k - 1]);
    VolumeSamples& latest = volume(false);  // (the one at t_prev is transient)
    visit(latest.sigma); visit(latest.er); visit(latest.eg); visit(latest.eb);
    if (near_misses) visit(grazed_to);
    if (lattice) visit(lattice_c);
    if (!preintegrated) return;
    for (auto& field : latest.integral) visit(field);
    visit(latest.shade);
  }

  VolumeSamples volume_samples_[2];
  int latest_volume_ = 0;  ///< which of volume_samples_ holds the samples at t
};

}  // namespace vismo::detail
