#include "advection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace insitu_demo {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The node's global index on the periodic grid: a ghost beyond either end
// is the node it copies, so both blocks meeting at the wrap compute the
// same coordinates (and the same face velocities) bitwise.
int wrapped(int global_index, int global_nodes) { return (global_index % global_nodes + global_nodes) % global_nodes; }

// What crosses a face with velocity `u` from the node below to the node
// above it: the upwind node's value.
double upwind_flux(double u, double below, double above) { return u > 0 ? u * below : u * above; }

struct Blob {
  double x, y, z, width;
};
constexpr Blob kBlobs[] = {{0.5 * std::numbers::pi, 0.5 * std::numbers::pi + 0.8, std::numbers::pi, 0.6},
                           {1.5 * std::numbers::pi + 0.5, 1.5 * std::numbers::pi, 0.5 * std::numbers::pi, 0.75}};

// Distance along one periodic axis, to the nearest image.
double periodic_distance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, kTwoPi - d);
}

}  // namespace

TracerAdvection::TracerAdvection(std::array<int, 3> first, std::array<int, 3> owned, int global_nodes,
                                 FlowParameters flow)
    : first_(first), owned_(owned), global_nodes_(global_nodes), spacing_(kTwoPi / global_nodes), flow_(flow) {
  for (std::size_t a = 0; a < 3; ++a) {
    AxisTables& t = tables_[a];
    for (int i = -1; i <= owned[a]; ++i) {
      const int g = wrapped(first[a] + i, global_nodes);
      const double node = g * spacing_, face = (g + 0.5) * spacing_;
      t.sin_node.push_back(std::sin(node));
      t.cos_node.push_back(std::cos(node));
      t.sin_face.push_back(std::sin(face));
      t.cos_face.push_back(std::cos(face));
    }
  }
  change_.resize(static_cast<std::size_t>(owned[0]) * owned[1] * owned[2]);
}

double TracerAdvection::max_speed_sum() const {
  const AxisTables &x = tables_[0], &y = tables_[1], &z = tables_[2];
  double largest = 0;
  for (int k = 0; k < owned_[2]; ++k)
    for (int j = 0; j < owned_[1]; ++j)
      for (int i = 0; i < owned_[0]; ++i) {
        const double u = flow_.vortex_speed * x.sin_node[i + 1] * y.cos_node[j + 1] * z.cos_node[k + 1];
        const double v = -flow_.vortex_speed * x.cos_node[i + 1] * y.sin_node[j + 1] * z.cos_node[k + 1];
        largest = std::max(largest, std::fabs(u) + std::fabs(v) + std::fabs(flow_.drift_speed));
      }
  return largest;
}

void TracerAdvection::initialise(GhostedField& tracer) const {
  for (int k = -1; k <= owned_[2]; ++k)
    for (int j = -1; j <= owned_[1]; ++j)
      for (int i = -1; i <= owned_[0]; ++i) {
        const double p[3] = {wrapped(first_[0] + i, global_nodes_) * spacing_,
                             wrapped(first_[1] + j, global_nodes_) * spacing_,
                             wrapped(first_[2] + k, global_nodes_) * spacing_};
        double value = 0;
        for (const Blob& b : kBlobs) {
          const double dx = periodic_distance(p[0], b.x), dy = periodic_distance(p[1], b.y),
                       dz = periodic_distance(p[2], b.z);
          value += std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * b.width * b.width));
        }
        tracer.at(i, j, k) = std::min(value, 1.0);
      }
}

void TracerAdvection::vorticity_z(GhostedField& out) const {
  const AxisTables &x = tables_[0], &y = tables_[1], &z = tables_[2];
  for (int k = -1; k <= owned_[2]; ++k)
    for (int j = -1; j <= owned_[1]; ++j)
      for (int i = -1; i <= owned_[0]; ++i)
        out.at(i, j, k) = 2 * flow_.vortex_speed * x.sin_node[i + 1] * y.sin_node[j + 1] * z.cos_node[k + 1];
}

void TracerAdvection::step(GhostedField& c, double dt) {
  const AxisTables &x = tables_[0], &y = tables_[1], &z = tables_[2];
  const double U = flow_.vortex_speed, w = flow_.drift_speed, factor = dt / spacing_;
  std::size_t at = 0;
  for (int k = 0; k < owned_[2]; ++k)
    for (int j = 0; j < owned_[1]; ++j)
      for (int i = 0; i < owned_[0]; ++i) {
        // Face velocities: table index n + 1 is node n, and the face above it.
        const double u_low = U * x.sin_face[i] * y.cos_node[j + 1] * z.cos_node[k + 1];
        const double u_high = U * x.sin_face[i + 1] * y.cos_node[j + 1] * z.cos_node[k + 1];
        const double v_low = -U * x.cos_node[i + 1] * y.sin_face[j] * z.cos_node[k + 1];
        const double v_high = -U * x.cos_node[i + 1] * y.sin_face[j + 1] * z.cos_node[k + 1];
        const double here = c.at(i, j, k);
        const double net_outflow =
            upwind_flux(u_high, here, c.at(i + 1, j, k)) - upwind_flux(u_low, c.at(i - 1, j, k), here) +
            upwind_flux(v_high, here, c.at(i, j + 1, k)) - upwind_flux(v_low, c.at(i, j - 1, k), here) +
            upwind_flux(w, here, c.at(i, j, k + 1)) - upwind_flux(w, c.at(i, j, k - 1), here);
        change_[at++] = -factor * net_outflow;
      }
  at = 0;
  for (int k = 0; k < owned_[2]; ++k)
    for (int j = 0; j < owned_[1]; ++j)
      for (int i = 0; i < owned_[0]; ++i) c.at(i, j, k) += change_[at++];
}

}  // namespace insitu_demo
