// The demo's physics: a tracer carried by a steady Taylor-Green vortex
// array with a uniform drift along z, on the periodic cube [0, 2 pi)^3,
//   u = U sin x cos y cos z,  v = -U cos x sin y cos z,  w = W,
// stepped by the donor-cell (first-order upwind, flux form) scheme over
// the control volumes around the nodes. The face velocities are
// divergence-free on the grid up to rounding (the differences of sin across
// a cell cancel in the sum), and each face's flux leaves one node and enters
// the next, so the tracer's total is conserved to rounding; and
// while no node sends out more than it holds in a step (Courant number
// dt (|u| + |v| + |w|) / h at most 1) it stays within its initial range.
#pragma once

#include <array>
#include <vector>

#include "ghosted_field.hpp"

namespace insitu_demo {

struct FlowParameters {
  double vortex_speed = 1.0;  ///< U
  double drift_speed = 0.5;   ///< W
};

class TracerAdvection {
 public:
  /// The block owning nodes first .. first + owned - 1 of `global_nodes`^3.
  TracerAdvection(std::array<int, 3> first, std::array<int, 3> owned, int global_nodes, FlowParameters flow);

  double spacing() const { return spacing_; }
  /// The largest |u| + |v| + |w| over this block's nodes: dt times it over
  /// the spacing is the Courant number of the unsplit scheme.
  double max_speed_sum() const;

  /// Two Gaussian blobs (peak 1, periodic images), ghosts included.
  void initialise(GhostedField& tracer) const;
  /// Vorticity along z, 2 U sin x sin y cos z, ghosts included.
  void vorticity_z(GhostedField& out) const;

  /// One step of length dt over the owned nodes (reads the ghosts, which
  /// the caller then refills).
  void step(GhostedField& tracer, double dt);

 private:
  std::array<int, 3> first_, owned_;
  int global_nodes_;
  double spacing_;
  FlowParameters flow_;
  // Per axis, sin and cos at the block's nodes and at the faces half a node
  // above them (index 0 is node -1, the low ghost): the velocities are
  // products of these.
  struct AxisTables {
    std::vector<double> sin_node, cos_node, sin_face, cos_face;
  };
  std::array<AxisTables, 3> tables_;
  std::vector<double> change_;  // the owned nodes' increments of one step
};

}  // namespace insitu_demo
