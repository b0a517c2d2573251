// vismo::Renderer: configuration, triggers, one publish of every due scene
// and view, and the hand-over of images to the output queue.
#include "vismo/renderer.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "cinema_database.hpp"
#include "config.hpp"
#include "config_file.hpp"
#include "field_registry.hpp"
#include "output_queue.hpp"
#include "shared_statistics.hpp"
#include "vismo/composite.hpp"
#include "vismo/detail/block_cache.hpp"
#include "vismo/detail/image_bytes.hpp"
#include "vismo/detail/ghost_layers.hpp"
#include "vismo/detail/shared_surveys.hpp"
#include "vismo/render.hpp"

namespace vismo {
namespace {

constexpr const char* kTextSourceName = "<configuration text>";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Marks the renderer busy for one call; a second thread entering throws.
class CallGuard {
 public:
  CallGuard(std::atomic<bool>& busy, const char* call) : busy_(busy) {
    if (busy_.exchange(true))
      throw Error(std::string("vismo::Renderer::") + call +
                  ": another call of this renderer is still running (one call at a time: see renderer.hpp)");
  }
  ~CallGuard() { busy_ = false; }
  CallGuard(const CallGuard&) = delete;
  CallGuard& operator=(const CallGuard&) = delete;

 private:
  std::atomic<bool>& busy_;
};

std::string joined_path(const std::string& directory, const std::string& name) {
  return (std::filesystem::path(directory) / name).string();
}

// Cinema's phi and theta (degrees): an orbit's azimuth and elevation; for an
// explicit view, the direction from the target to the eye around world z.
std::pair<double, double> cinema_angles(const detail::ViewSpec& view, const Camera& camera) {
  if (!view.eye) return {view.azimuth_deg, view.elevation_deg};
  constexpr double kDegrees = 180.0 / 3.14159265358979323846;
  const Vec3d back = -camera.forward();
  // + 0.0 turns a negative zero into the 0 a table should show.
  return {std::atan2(back.y, back.x) * kDegrees + 0.0, std::asin(std::clamp(back.z, -1.0, 1.0)) * kDegrees + 0.0};
}

// The scene's parameters for its Cinema table: each isosurface's level as
// drawn (a sigmas level resolved for this step).
std::vector<detail::CinemaDatabase::Parameter> cinema_parameters(const Scene& scene) {
  std::vector<detail::CinemaDatabase::Parameter> parameters;
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k)
    parameters.emplace_back("level_" + std::to_string(k), scene.isosurfaces[k].level);
  return parameters;
}

}  // namespace

struct Renderer::Impl {
  Communicator* comm = nullptr;  // null: one process
  SerialCommunicator serial;
  ConfigSource source;
  std::string text;
  std::string file_name;
  detail::FileStamp stamp;
  detail::FileStamp rejected_stamp;  // the last bad edit, reported once
  detail::RendererConfig config;
  std::vector<detail::TriggerState> trigger_states;
  detail::FieldRegistry fields;
  std::map<std::string, detail::CinemaDatabase> cinema;  // by scene name
  std::unique_ptr<detail::OutputQueue> queue;
  LogCallback log;
  mutable std::atomic<bool> busy{false};

  explicit Impl(Communicator* c, const ConfigSource& s) : comm(c), source(s) {
    file_name = source.is_file() ? source.value() : kTextSourceName;
    log = [this](LogLevel level, const std::string& message) {
      if (rank() != 0) return;
      std::fprintf(stderr, "vismo: %s%s\n", level == LogLevel::warning ? "warning: " : "", message.c_str());
    };
    std::optional<std::string> initial = source.value();
    if (source.is_file()) initial = read_on_rank0();
    install(detail::parse_config(*initial, file_name), *initial);
    // The writer loads OpenImageIO on first use (about a second): pay that
    // here, at set-up, rather than inside the first publish; on every rank
    // when images are spread over the ranks, else on rank 0 only.
    if (rank() == 0 || config.output.spread) {
      try {
        load_image_writer();
      } catch (const Error& e) {
        queue->keep_error(e.what());
      }
    }
  }

  int rank() const { return comm ? comm->rank() : 0; }
  Communicator& communicator() { return comm ? *comm : serial; }

  // Rank 0 reads the file; every rank gets its text (or its failure).
  std::string read_on_rank0() {
    std::optional<std::string> text_here;
    std::string failure;
    if (rank() == 0) {
      stamp = detail::stamp_of(source.value());
      text_here = detail::read_config_file(source.value(), failure);
    }
    return *detail::share_from_rank0(comm, text_here, failure, file_name);
  }

  void install(detail::RendererConfig next, const std::string& next_text) {
    const bool same_output = queue && config.output.asynchronous == next.output.asynchronous &&
                             config.output.writer_threads == next.output.writer_threads &&
                             config.output.queue_depth == next.output.queue_depth &&
                             config.output.when_full == next.output.when_full;
    std::vector<detail::TriggerState> states;
    for (const detail::SceneConfig& s : next.scenes) {
      detail::TriggerState state;
      for (std::size_t i = 0; i < config.scenes.size(); ++i)
        if (config.scenes[i].name == s.name) state = trigger_states[i];
      states.push_back(state);
    }
    if (!same_output) {
      std::string pending;
      if (queue) {
        queue->wait_until_idle();
        pending = queue->take_error();
      }
      const int threads = next.output.asynchronous ? next.output.writer_threads : 0;
      queue = std::make_unique<detail::OutputQueue>(threads, next.output.queue_depth, next.output.when_full);
      if (!pending.empty()) queue->keep_error(pending);
    }
    prepare_directory(next.output.directory);
    config = std::move(next);
    trigger_states = std::move(states);
    text = next_text;
  }

  // Rank 0 makes the output folder; a failure shows as the first write error.
  void prepare_directory(const std::string& directory) const {
    if (rank() != 0) return;
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
  }

  // Before a publish: rank 0 looks at the file; a changed one is re-read and
  // parsed on every rank; a bad edit keeps the configuration in use.
  void reload_if_changed() {
    if (!source.is_file()) return;
    std::optional<std::string> text_here;
    std::string failure;
    if (rank() == 0) {
      const detail::FileStamp now = detail::stamp_of(source.value());
      if (!(now == stamp) && !(now == rejected_stamp)) {
        text_here = detail::read_config_file(source.value(), failure);
        if (text_here && *text_here == text) {
          stamp = now;  // touched, not changed
          text_here.reset();
        } else {
          rejected_stamp = now;  // until it parses
        }
      }
    }
    try {
      const std::optional<std::string> changed = detail::share_from_rank0(comm, text_here, failure, file_name);
      if (!changed) return;
      install(detail::parse_config(*changed, file_name), *changed);
      if (rank() == 0) {
        stamp = rejected_stamp;
        rejected_stamp = {};
      }
      log(LogLevel::info, "re-read the configuration " + file_name);
    } catch (const ConfigError& e) {
      log(LogLevel::warning, std::string(e.what()) + " (keeping the last good configuration)");
    }
  }

  // A write error of an image not yet reported, on every rank.
  void surface_write_errors() {
    const std::string local = queue->take_error();
    if (comm) {
      agree_and_gather(*comm, local, {});
    } else if (!local.empty()) {
      throw IoError(local);
    }
  }

  // Gives empty element field names the first registered field, and checks
  // that every named field is registered (the same on every rank).
  Scene bind_fields(const detail::SceneConfig& sc, std::size_t index) const {
    const std::string key = "scenes[" + std::to_string(index) + "] '" + sc.name + "'";
    if (fields.empty()) throw InvalidArgument(key + ": no field is registered (Renderer::add_field)");
    const std::string first = fields.first_name();
    Scene scene = sc.scene;
    const auto bind = [&](std::string& name, const std::string& element) {
      if (name.empty()) name = first;
      if (!fields.has(name))
        throw InvalidArgument(key + "." + element + ": no field '" + name + "' is registered (registered: " +
                              fields.names() + ")");
    };
    for (std::size_t i = 0; i < scene.isosurfaces.size(); ++i)
      bind(scene.isosurfaces[i].field, "isosurfaces[" + std::to_string(i) + "].field");
    for (std::size_t i = 0; i < scene.slices.size(); ++i)
      bind(scene.slices[i].field, "slices[" + std::to_string(i) + "].field");
    if (scene.volume) bind(scene.volume->field, "volume.field");
    return scene;
  }

  // The world box of every rank's blocks (one reduction).
  Box3 domain() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double ends[6] = {kInf, kInf, kInf, kInf, kInf, kInf};
    for (const FieldSet& set : fields.field_sets()) {
      const Box3 b = field_bounds(set.front());
      for (int a = 0; a < 3; ++a) {
        ends[a] = std::min(ends[a], b.lo[a]);
        ends[3 + a] = std::min(ends[3 + a], -b.hi[a]);
      }
    }
    communicator().allreduce(ends, 6, ReduceOp::min);
    if (!(ends[0] < kInf)) throw InvalidArgument("vismo::Renderer::publish: no rank registered any block");
    return {{ends[0], ends[1], ends[2]}, {-ends[3], -ends[4], -ends[5]}};
  }

  bool condition_holds(const detail::FieldCondition& c, detail::SharedStatistics& statistics) {
    using Statistic = detail::FieldCondition::Statistic;
    if (c.statistic == Statistic::mean) return c.holds(statistics.moments(c.field).mean);
    const ValueRange range = statistics.extrema(c.field);
    return c.holds(c.statistic == Statistic::min ? range.lo : range.hi);
  }

  // One image, surveyed through the publish's `surveys`: it is the image
  // render_blocks (render_distributed) makes of the same scene and camera.
  // What the queue holds of it: for an 8-bit format its 8-bit pixels (3 or
  // 4 bytes a pixel), converted band by band as the bands are composited,
  // so that no float image of the whole view (20 bytes a pixel) is made;
  // for EXR the float image, whose colour and depth it writes, put together
  // from the bands.
  RenderStats render_view(const Scene& scene, const Camera& camera, const std::vector<FieldSet>& sets,
                          const std::string& path, int writer_rank, detail::SurveyCache& surveys) {
    Scene s = scene;
    s.camera = camera;
    s.output.clear();
    detail::OutputJob job;
    job.path = path;
    job.options = config.output.write_options;
    const bool keeps_float = config.output.format == "exr";
    detail::BandAssembly image;
    const int channels = job.options.alpha ? 4 : 3;
    const detail::BandConsumer consume = [&](const detail::FrameBand& band, Image pixels) {
      if (keeps_float) image(band, std::move(pixels));
      else detail::band_bytes(band, pixels, channels, job.pixels);
    };
    RenderStats stats;
    if (comm) {
      CompositeOptions options;
      options.image_rank = writer_rank;
      stats = detail::render_distributed_sharing(*comm, sets, s, options, surveys, consume).stats;
    } else {
      stats = detail::render_blocks_sharing(sets, s, surveys, consume).stats;
    }
    if (keeps_float) job.image = image.take();
    if (job.image.width() > 0 || !job.pixels.bytes.empty()) {
      const auto start = std::chrono::steady_clock::now();
      queue->push(std::move(job));
      stats.stages.output = seconds_since(start);
    }
    return stats;
  }

  // Every view of one scene; a Cinema scene's images go into NAME.cdb.
  void render_scene(const detail::SceneConfig& sc, const Scene& resolved, const Box3& box,
                    const std::vector<FieldSet>& sets, std::int64_t step, double time, PublishReport& report,
                    detail::SurveyCache& surveys) {
    std::string folder = config.output.directory;
    detail::CinemaDatabase* database = nullptr;
    if (sc.cinema) {
      folder = joined_path(folder, sc.name + ".cdb");
      database = &cinema.try_emplace(sc.name, folder).first->second;
      prepare_directory(folder);
    }
    for (const detail::ViewSpec& view : sc.views) {
      const Camera camera = detail::view_camera(view, box);
      const std::string file = config.output.name.expand(sc.name, view.name, step, time) + "." + config.output.format;
      PublishedImage image;
      image.scene = sc.name;
      image.view = view.name;
      image.path = joined_path(folder, file);
      // Spread: different images of one step finish (and encode) on different ranks.
      const std::size_t ranks = comm ? static_cast<std::size_t>(comm->size()) : 1;
      image.writer_rank = config.output.spread ? static_cast<int>(report.images.size() % ranks) : 0;
      image.stats = render_view(resolved, camera, sets, image.path, image.writer_rank, surveys);
      report.images.push_back(std::move(image));
      if (database) {
        const auto [phi, theta] = cinema_angles(view, camera);
        database->add(time, phi, theta, step, view.name, file, cinema_parameters(resolved));
      }
    }
    if (database && rank() == 0) {
      try {
        database->write();
      } catch (const Error& e) {
        queue->keep_error(e.what());  // reported on every rank by the next publish or close
      }
    }
  }

  // Scene `i` with its fields bound, when its cadence allows (step, time).
  std::optional<Scene> bind_if_due(std::size_t i, std::int64_t step, double time) const {
    const detail::SceneConfig& sc = config.scenes[i];
    if (!detail::cadence_allows(sc.trigger, trigger_states[i], step, time)) return std::nullopt;
    if (sc.trigger.condition && !fields.has(sc.trigger.condition->field))
      throw InvalidArgument("scenes[" + std::to_string(i) + "].trigger.condition.field: no field '" +
                            sc.trigger.condition->field + "' is registered (registered: " + fields.names() + ")");
    return bind_fields(sc, i);
  }

  // The scenes due now, bound to the fields. A problem on any rank (an
  // earlier write error, a field this rank did not register) is thrown on
  // every rank here, before any collective of the rendering.
  std::vector<std::pair<std::size_t, Scene>> due_scenes(std::int64_t step, double time) {
    std::string problem = queue->take_error();
    if (!comm && !problem.empty()) throw IoError(problem);
    std::vector<std::pair<std::size_t, Scene>> due;
    try {
      for (std::size_t i = 0; i < config.scenes.size(); ++i)
        if (std::optional<Scene> bound = bind_if_due(i, step, time)) due.emplace_back(i, std::move(*bound));
    } catch (const std::exception& e) {
      if (!comm) throw;
      if (problem.empty()) problem = e.what();
    }
    if (comm) agree_and_gather(*comm, problem, {});
    return due;
  }

  // The ghost layers the blocks of the due scenes' fields lack
  // (RenderOptions::fetch_ghost_layers), fetched once for all of them.
  detail::CompletedBlocks complete_ghost_layers(const std::vector<FieldSet>& sets,
                                                const std::vector<std::pair<std::size_t, Scene>>& due) {
    std::vector<std::string> names;
    for (const auto& due_scene : due)
      for (const std::string& name : detail::fields_fetching_ghosts(due_scene.second)) names.push_back(name);
    return comm ? detail::complete_ghost_layers(*comm, sets, names, true, 0) : detail::complete_ghost_layers(sets, names, 0);
  }

  PublishReport publish(std::int64_t step, double time) {
    const auto start = std::chrono::steady_clock::now();
    reload_if_changed();
    PublishReport report;
    const std::vector<std::pair<std::size_t, Scene>> due = due_scenes(step, time);
    if (!due.empty()) {
      const Box3 box = domain();
      const std::vector<FieldSet> sets = fields.field_sets();
      const detail::CompletedBlocks completed = complete_ghost_layers(sets, due);
      detail::SharedStatistics statistics(communicator(), fields);
      // Surveys of this step's arrays: dropped when publish returns, since
      // the simulation may change the arrays before the next one.
      const std::shared_ptr<detail::SurveyCache> surveys = detail::make_survey_cache();
      for (const auto& [i, bound] : due) {
        const detail::SceneConfig& sc = config.scenes[i];
        if (sc.trigger.condition && !condition_holds(*sc.trigger.condition, statistics)) continue;
        detail::record_firing(sc.trigger, trigger_states[i], time);
        const Scene resolved = statistics.resolve(bound, "scenes[" + std::to_string(i) + "]");
        render_scene(sc, resolved, box, resolved.options.fetch_ghost_layers ? completed.blocks : sets, step, time,
                     report, *surveys);
      }
    }
    report.dropped_images = queue->dropped();
    report.queued_images = queue->queued();
    report.queued_bytes = queue->bytes_held();
    report.held_bytes = report.queued_bytes + detail::BlockCache::cached_bytes();
    report.field_bytes = fields.field_bytes();
    report.blocking_seconds = seconds_since(start);
    return report;
  }

  void close() {
    queue->wait_until_idle();
    surface_write_errors();
  }
};

Renderer::Renderer(const ConfigSource& source) : impl_(std::make_unique<Impl>(nullptr, source)) {}

Renderer::Renderer(Communicator& comm, const ConfigSource& source)
    : impl_(std::make_unique<Impl>(&comm, source)) {}

Renderer::~Renderer() {
  impl_->queue->wait_until_idle();
  const std::string failure = impl_->queue->take_error();
  if (!failure.empty() && impl_->log) impl_->log(LogLevel::warning, "an image was not written: " + failure);
}

void Renderer::add_field(const std::string& name, const std::vector<AnyField>& blocks) {
  CallGuard guard(impl_->busy, "add_field");
  impl_->fields.add(name, blocks);
}

bool Renderer::due(std::int64_t step, double time) const {
  CallGuard guard(impl_->busy, "due");
  for (std::size_t i = 0; i < impl_->config.scenes.size(); ++i)
    if (detail::cadence_allows(impl_->config.scenes[i].trigger, impl_->trigger_states[i], step, time)) return true;
  return false;
}

PublishReport Renderer::publish(std::int64_t step, double time) {
  CallGuard guard(impl_->busy, "publish");
  return impl_->publish(step, time);
}

void Renderer::close() {
  CallGuard guard(impl_->busy, "close");
  impl_->close();
}

void Renderer::set_log(LogCallback log) {
  CallGuard guard(impl_->busy, "set_log");
  impl_->log = std::move(log);
}

const std::string& Renderer::configuration_text() const { return impl_->text; }

}  // namespace vismo
