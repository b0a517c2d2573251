// The paper's Table 1 and its companions, as synthetic_spheres --table1
// prints them: every time is the median of several renders after a warm-up,
// including PNG output (the paper's times include BMP output).
#include "table1.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "vismo/vismo.hpp"

namespace vismo::spheres {
namespace {

using Clock = std::chrono::steady_clock;

// Paper, NEC SX-Aurora TSUBASA, 2 VEs, P = 2, n = 240, 2048 x 1024.
constexpr double kPaperTable1[3][4] = {{1.61, 2.06, 1.65, 1.39}, {0.88, 1.14, 2.32, 3.66}, {0.66, 1.46, 1.71, 4.52}};
constexpr double kRadius[3] = {1.0, 0.5, 0.25};
constexpr const char* kRadiusName[3] = {"R", "R/2", "R/4"};

struct Case {
  Params data;
  int width, height;
};

struct Measured {
  RenderStats stats;  // of the median render (rank 0's view)
  std::optional<CompositeStats> composite;
};

Scene scene_for(const Table1Settings& t, const Case& c, const std::string& output) {
  Scene scene = surface_scene(c.data, t.view, c.width, c.height);
  scene.options = t.render;
  scene.output = output;
  scene.output_options = t.output_options;
  return scene;
}

// The median (by total time) of `repeat` frames after one warm-up.
Measured measure(ProcessGroup& group, const Table1Settings& t, const Case& c, const std::string& output) {
  const std::vector<float> values = make_subdomain(c.data);
  const std::vector<AnyField> blocks = rank_blocks(group, values, c.data);
  const Scene scene = scene_for(t, c, output);
  std::vector<Measured> runs;
  for (int i = 0; i <= t.repeat; ++i) {
    Frame f = render_frame(group, blocks, scene, t.composite);
    if (i > 0) runs.push_back(Measured{f.stats, f.composite});
  }
  std::sort(runs.begin(), runs.end(), [](const Measured& a, const Measured& b) { return a.stats.total < b.stats.total; });
  return runs[runs.size() / 2];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void print_stage_row(const char* name, const RenderStats& s) {
  std::printf("| %-22s | %7.3f | %7.3f | %7.3f | %7.3f | %7.3f | %7.3f | **%7.3f** | %6.1f |\n", name,
              s.stages.block_survey, s.stages.ray_queue, s.stages.ray_casting, s.stages.compaction,
              s.stages.compositing, s.stages.output, s.total, s.avg_live_lanes());
}

// Compositing alone, per strategy, of the 2-sphere frame's layers: each
// rank renders its layer once, then every strategy composites copies of it.
void composite_section(ProcessGroup& group, const Table1Settings& t, double frame_seconds) {
  Case c{t.base, t.width, t.height};
  c.data.K = 1;
  c.data.s = 1.0;
  const std::vector<float> values = make_subdomain(c.data);
  const std::vector<AnyField> blocks = rank_blocks(group, values, c.data);
  const Scene scene = scene_for(t, c, "");
  const Camera camera = *scene.camera;
  RenderResult local;
  PixelRect bounds;
  std::optional<Box3> box;
  if (!blocks.empty()) {
    local = render_local(blocks, scene);
    for (const AnyField& b : blocks) {
      const PixelRect r = detail::screen_footprint(camera, c.width, c.height, field_bounds(b));
      bounds = bounds.empty() ? r : PixelRect{std::min(bounds.x0, r.x0), std::min(bounds.y0, r.y0),
                                              std::max(bounds.x1, r.x1), std::max(bounds.y1, r.y1)};
      const Box3 fb = field_bounds(b);
      box = box ? Box3{{std::min(box->lo.x, fb.lo.x), std::min(box->lo.y, fb.lo.y), std::min(box->lo.z, fb.lo.z)},
                       {std::max(box->hi.x, fb.hi.x), std::max(box->hi.y, fb.hi.y), std::max(box->hi.z, fb.hi.z)}}
                : fb;
    }
  }
  if (frame_seconds <= 0) {
    // The frame time the compositing share is taken of.
    std::vector<double> totals;
    for (int i = 0; i <= t.repeat; ++i) {
      const Frame f = render_frame(group, blocks, scene, t.composite);
      if (i > 0) totals.push_back(f.stats.total);
    }
    frame_seconds = median(totals);
  }
  Communicator& comm = group.comm();
  // What a message costs here, for the cost model: ranks 0 and 1 exchange
  // a small and an image-sized message (the others wait).
  double message_seconds[2] = {0, 0};
  const std::size_t message_bytes[2] = {64, std::size_t{4} << 20};
  for (int m = 0; m < 2; ++m) {
    std::vector<double> times;
    for (int i = 0; i <= 4 * t.repeat; ++i) {
      ByteBuffer out(message_bytes[m], std::byte{1});
      comm.barrier();
      const Clock::time_point t0 = Clock::now();
      if (group.rank() < 2) {
        comm.start_send(std::move(out), 1 - group.rank(), 77);
        comm.receive(1 - group.rank(), 77);
        comm.finish_sends();
      }
      double v = std::chrono::duration<double>(Clock::now() - t0).count();
      comm.allreduce(&v, 1, ReduceOp::max);
      if (i > 0) times.push_back(v);
    }
    message_seconds[m] = median(times);
  }
  if (group.rank() == 0) {
    std::printf("\nMessages between ranks 0 and 1 (both ways at once, median): %zu B in %.1f us, %.1f MB in %.2f ms "
                "(%.2f GB/s each way)\n",
                message_bytes[0], 1e6 * message_seconds[0], static_cast<double>(message_bytes[1]) / 1e6,
                1e3 * message_seconds[1], static_cast<double>(message_bytes[1]) / message_seconds[1] / 1e9);
    std::printf("\nCompositing per strategy: 2 spheres R, %dx%d, P = %d subdomains on %d rank(s), median of %d after a "
                "warm-up (max over ranks; includes flattening onto the background)\n\n",
                c.width, c.height, c.data.P, group.size(), t.repeat);
    std::printf("| strategy | compositing s (median) | exchange s | gather s | MB sent (max rank) | share of the %.3f s frame |\n",
                frame_seconds);
    std::printf("|---|---|---|---|---|---|\n");
  }
  // Strategies take turns within each repetition, so that drifting load
  // on a shared machine falls on all of them alike.
  const CompositeStrategy strategies[3] = {CompositeStrategy::binary_swap, CompositeStrategy::radix_k,
                                           CompositeStrategy::direct_send};
  std::vector<double> seconds[3], exchange[3], gather[3];
  double mbytes[3] = {0, 0, 0};
  for (int i = 0; i <= t.repeat; ++i) {
    for (int k = 0; k < 3; ++k) {
      CompositeOptions options = t.composite;
      options.strategy = strategies[k];
      LayerContribution mine{local.image.width() != 0 ? local.image : Image(), bounds, box};
      comm.barrier();
      const Clock::time_point t0 = Clock::now();
      CompositeStats cs;
      Image image = composite_layers(comm, std::move(mine), camera, c.width, c.height, CompositeOperator::depth,
                                     options, &cs);
      if (image.width() != 0) flatten_onto_background(image, scene.background);
      double v[4] = {std::chrono::duration<double>(Clock::now() - t0).count(), cs.exchange_seconds,
                     cs.gather_seconds, static_cast<double>(cs.bytes_sent) / 1e6};
      comm.allreduce(v, 4, ReduceOp::max);
      if (i == 0) continue;  // warm-up
      seconds[k].push_back(v[0]);
      exchange[k].push_back(v[1]);
      gather[k].push_back(v[2]);
      mbytes[k] = std::max(mbytes[k], v[3]);
    }
  }
  if (group.rank() == 0)
    for (int k = 0; k < 3; ++k) {
      const double s = median(seconds[k]);
      std::printf("| %s | %.4f | %.4f | %.4f | %.1f | %.1f%% |\n", composite_strategy_name(strategies[k]), s,
                  median(exchange[k]), median(gather[k]), mbytes[k], 100.0 * s / frame_seconds);
    }
  if (group.rank() == 0)
    std::printf("\nDefault for %d ranks: %s\n", group.size(), composite_strategy_name(default_composite_strategy(group.size())));
}

}  // namespace

void run_table1(ProcessGroup& group, const Table1Settings& t) {
  const bool root = group.rank() == 0;
  const std::string png =
      (std::filesystem::temp_directory_path() / ("vismo_table1_rank0_" + std::to_string(::getpid()) + ".png")).string();
  double frame_2_spheres = 0;
  if (!t.composite_only) {
    if (root) {
      std::printf("Table 1: visualization time per image (s), P = %d, n = %d, %dx%d, %s view, %d rank(s); median of %d "
                  "after a warm-up, PNG output included. In brackets: the paper (NEC SX-Aurora TSUBASA, 2 VEs).\n\n",
                  t.base.P, t.base.n, t.width, t.height, t.view.c_str(), group.size(), t.repeat);
      std::fflush(stdout);
    }
    Measured m[3][4];
    for (int row = 0; row < 3; ++row)
      for (int K = 1; K <= 4; ++K) {
        Case c{t.base, t.width, t.height};
        c.data.K = K;
        c.data.s = kRadius[row];
        m[row][K - 1] = measure(group, t, c, png);
      }
    if (root) {
      std::printf("| radius | %d spheres | %d spheres | %d spheres | %d spheres |\n", t.base.P * 1, t.base.P * 8,
                  t.base.P * 27, t.base.P * 64);
      std::printf("|---|---|---|---|---|\n");
      for (int row = 0; row < 3; ++row) {
        std::printf("| %s |", kRadiusName[row]);
        for (int k = 0; k < 4; ++k) std::printf(" %.3f (%.2f) |", m[row][k].stats.total, kPaperTable1[row][k]);
        std::printf("\n");
      }
      std::printf("\nStages (s) as in the paper's section 3.2 (render stages: slowest rank) and average live lanes "
                  "per batch step (paper, 2 spheres R: survey 0.18, queue 0.10, casting 1.28 incl. 0.32 compaction, "
                  "output 0.02; 182.4 lanes of 256)\n\n");
      std::printf("| case | survey | queue | casting | compaction | compositing | output | total | lanes |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      for (int row = 0; row < 3; ++row)
        for (int k = 0; k < 4; ++k) {
          const std::string name = std::to_string(t.base.P * (k + 1) * (k + 1) * (k + 1)) + " spheres, " +
                                   kRadiusName[row];
          print_stage_row(name.c_str(), m[row][k].stats);
        }
    }
    frame_2_spheres = m[0][0].stats.total;

    // Section 3.3: image size and grid resolution, 2 spheres R.
    Case small{t.base, t.width / 2, t.height / 2};
    small.data.K = 1;
    small.data.s = 1.0;
    Case coarse{t.base, t.width, t.height};
    coarse.data.K = 1;
    coarse.data.s = 1.0;
    coarse.data.n = 120;
    const Measured ms = measure(group, t, small, png);
    const Measured mc = measure(group, t, coarse, png);
    if (root) {
      std::printf("\nSection 3.3 (2 spheres, R):\n\n");
      std::printf("| case | survey | queue | casting | compaction | compositing | output | total | lanes |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      print_stage_row("2048x1024, n = 240", m[0][0].stats);
      const std::string small_name = std::to_string(small.width) + "x" + std::to_string(small.height) + ", n = " +
                                     std::to_string(t.base.n);
      print_stage_row(small_name.c_str(), ms.stats);
      print_stage_row("2048x1024, n = 120", mc.stats);
      std::printf("\npaper: 1.61 s (2048x1024), 0.56 s (1024x512), 0.96 s (n = 120); here %.3f, %.3f, %.3f s "
                  "(ratios %.2f and %.2f; paper 0.35 and 0.60)\n",
                  m[0][0].stats.total, ms.stats.total, mc.stats.total, ms.stats.total / m[0][0].stats.total,
                  mc.stats.total / m[0][0].stats.total);
      const RenderStats& s = m[0][0].stats;
      std::printf("\n%s backend (SIMD target %s), %d thread(s) per rank, batch %d\n", s.backend.c_str(),
                  s.simd_target.c_str(), s.threads, s.batch_size);
    }
    std::error_code ignored;
    if (root) std::filesystem::remove(png, ignored);
  }
  if (group.distributed()) composite_section(group, t, frame_2_spheres);
  else if (root) std::printf("\n(compositing per strategy needs more than one rank: run under mpirun -np 2, 4, 8)\n");
  std::fflush(stdout);
}

}  // namespace vismo::spheres
