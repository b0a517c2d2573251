// A small 3-D MPI simulation rendered in situ by vismo::Renderer: a tracer
// advected by a periodic Taylor-Green vortex (advection.hpp) on N^3 nodes
// cut into 3-D blocks over the ranks (block_decomposition.hpp); each rank
// owns disjoint nodes and keeps one ghost layer, refilled by a halo exchange
// after every step (halo_exchange.hpp). The images come from a YAML file
// (insitu_demo.yaml beside this file: an isosurface, slices and a volume
// from several views, every few steps). docs/insitu_demo.md walks through
// the coupling.
#include <fenv.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "advection.hpp"
#include "block_decomposition.hpp"
#include "config_source.hpp"
#include "ghosted_field.hpp"
#include "halo_exchange.hpp"
#include "options.hpp"
#include "step_log.hpp"
#include "vismo/image_io.hpp"
#include "vismo/mpi/communicator.hpp"
#include "vismo/renderer.hpp"

namespace insitu_demo {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A view of this rank's block, ghosts and all, placed in the periodic global
// grid: vismo renders the cells up to the next block from the high ghost
// layer, so every cell of the cube is drawn once, without seams.
vismo::FieldView<double> block_view(const GhostedField& field, const BlockDecomposition& blocks, double spacing,
                                    const std::string& name) {
  const auto& first = blocks.first();
  const int global = blocks.global_nodes();
  vismo::FieldLayout layout;
  layout.ghost = 1;
  layout.allocated = {field.allocated[0], field.allocated[1], field.allocated[2]};
  layout.placement = vismo::GridPlacement{{first[0], first[1], first[2]}, {global, global, global}, {true, true, true}};
  return vismo::FieldView<double>(field.values.data(), {field.owned[0], field.owned[1], field.owned[2]},
                                  {first[0] * spacing, first[1] * spacing, first[2] * spacing},
                                  {spacing, spacing, spacing}, layout, name);
}

// The largest stable step for the chosen Courant number (the same on every
// rank: a maximum reduces exactly).
double time_step(const TracerAdvection& physics, double courant, MPI_Comm comm) {
  double speed = physics.max_speed_sum();
  MPI_Allreduce(MPI_IN_PLACE, &speed, 1, MPI_DOUBLE, MPI_MAX, comm);
  return courant * physics.spacing() / speed;
}

// The tracer's total (sum over owned nodes times the cell volume) and range
// over every rank: what the summary checks the scheme against.
struct TracerTotals {
  double total = 0, min = 0, max = 0;
};
TracerTotals tracer_totals(const GhostedField& tracer, double spacing, MPI_Comm comm) {
  double sum = 0, low = tracer.at(0, 0, 0), high = low;
  for (int k = 0; k < tracer.owned[2]; ++k)
    for (int j = 0; j < tracer.owned[1]; ++j)
      for (int i = 0; i < tracer.owned[0]; ++i) {
        const double c = tracer.at(i, j, k);
        sum += c;
        low = std::min(low, c);
        high = std::max(high, c);
      }
  TracerTotals t;
  MPI_Allreduce(&sum, &t.total, 1, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(&low, &t.min, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(&high, &t.max, 1, MPI_DOUBLE, MPI_MAX, comm);
  t.total *= spacing * spacing * spacing;
  return t;
}

int run(const DemoOptions& options) {
  vismo::load_image_writer_in_background();  // OpenImageIO loads while the set-up runs
  const BlockDecomposition blocks(MPI_COMM_WORLD, options.nodes);
  vismo::MpiCommunicator comm(blocks.cart());
  TracerAdvection physics(blocks.first(), blocks.owned(), options.nodes, FlowParameters{});
  GhostedField tracer(blocks.owned()), vorticity(blocks.owned());
  const HaloExchange halo(blocks, tracer);
  physics.initialise(tracer);
  halo.exchange(tracer);
  physics.vorticity_z(vorticity);
  const double dt = time_step(physics, options.courant, blocks.cart());
  const TracerTotals initial = tracer_totals(tracer, physics.spacing(), blocks.cart());

  // The coupling: fields registered once as views of the arrays the
  // simulation steps in place. publish() reads them only while it runs and
  // the simulation changes them only between publishes, so no copy is needed.
  vismo::Renderer renderer(comm, demo_config(comm, options.config, options.output));
  renderer.add_field("tracer", {block_view(tracer, blocks, physics.spacing(), "tracer")});
  renderer.add_field("vorticity_z", {block_view(vorticity, blocks, physics.spacing(), "vorticity_z")});

  if (blocks.rank() == 0)
    std::printf("%d ranks as %dx%dx%d blocks of %d^3 nodes, dt %.5f (Courant number %.2f), steps 0..%d\n",
                comm.size(), blocks.blocks()[0], blocks.blocks()[1], blocks.blocks()[2], options.nodes, dt,
                options.courant, options.steps);
  StepLog log(blocks.cart());
  double time = 0;
  for (int step = 0; step <= options.steps; ++step) {
    const Clock::time_point start = Clock::now();
    if (step > 0) {
      physics.step(tracer, dt);
      halo.exchange(tracer);
      time = step * dt;
    }
    const double simulation_seconds = seconds_since(start);
    if (renderer.due(step, time)) {
      const vismo::PublishReport report = renderer.publish(step, time);
      log.record(step, time, simulation_seconds, &report);
    } else {
      log.record(step, time, simulation_seconds, nullptr);
    }
  }
  const Clock::time_point close_start = Clock::now();
  renderer.close();
  log.print_summary(seconds_since(close_start));

  const TracerTotals final_totals = tracer_totals(tracer, physics.spacing(), blocks.cart());
  if (blocks.rank() == 0)
    std::printf("tracer: total %.9f, relative change %.1e; range [%.4f, %.4f] (initially [%.4f, %.4f])\n",
                final_totals.total, (final_totals.total - initial.total) / initial.total, final_totals.min,
                final_totals.max, initial.min, initial.max);
  return 0;
}

}  // namespace
}  // namespace insitu_demo

int main(int argc, char** argv) {
  vismo::MpiSession mpi(argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  try {
    const insitu_demo::DemoOptions options = insitu_demo::parse_options(argc, argv, INSITU_DEMO_DEFAULT_CONFIG);
    if (options.help) {
      if (rank == 0) std::fputs(insitu_demo::usage(), stdout);
      return 0;
    }
    // As a code built with gfortran -ffpe-trap=invalid,zero,overflow runs.
    if (options.trap_fp) feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
    return insitu_demo::run(options);
  } catch (const std::exception& e) {
    // Every failure here happens on every rank alike (the same arguments,
    // collective configuration errors), so each rank can leave on its own.
    std::fprintf(stderr, "insitu_demo (rank %d): %s\n", rank, e.what());
    return 1;
  }
}
