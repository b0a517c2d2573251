// The in-situ renderer: a simulation registers its fields once, then asks
// each step whether images are due and publishes them; scenes, views,
// triggers and output come from a YAML configuration (docs/config.md).
// Target vismo::insitu.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/error.hpp"
#include "vismo/field.hpp"
#include "vismo/stats.hpp"

namespace vismo {

/// A mistake in a configuration: what() is "file:line:column: key.path:
/// message" (line and column 1-based; 0 where the mistake has no place,
/// such as an empty file). Every rank raises the same ConfigError.
class ConfigError : public Error {
 public:
  ConfigError(std::string file, int line, int column, std::string key_path, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  /// Dotted path of the key, with sequence indices: "scenes[1].views[0].fov".
  const std::string& key_path() const { return key_path_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
};

/// Where a configuration comes from. A file is looked at again before every
/// publish and re-read when it changed; text is fixed.
class ConfigSource {
 public:
  static ConfigSource file(std::string path) { return ConfigSource(std::move(path), true); }
  static ConfigSource text(std::string yaml) { return ConfigSource(std::move(yaml), false); }
  const std::string& value() const { return value_; }
  bool is_file() const { return is_file_; }

 private:
  ConfigSource(std::string value, bool is_file) : value_(std::move(value)), is_file_(is_file) {}
  std::string value_;
  bool is_file_;
};

/// One image a publish made.
struct PublishedImage {
  std::string scene;
  std::string view;
  /// The file it goes to (output.directory joined with the name template).
  std::string path;
  /// The rank that composites and writes it: image k of a publish on rank
  /// k mod ranks (output.spread), else rank 0.
  int writer_rank = 0;
  RenderStats stats;
};

/// What one publish did on this rank.
struct PublishReport {
  std::vector<PublishedImage> images;
  /// Wall seconds publish() kept the caller: configuration check, rendering,
  /// compositing, and handing images to the writers (all of the writing
  /// when output.asynchronous is false).
  double blocking_seconds = 0;
  /// Images dropped since the renderer was made because the output queue
  /// was full under when_full: drop_oldest (the same count on every rank
  /// that writes).
  std::uint64_t dropped_images = 0;
  /// Images waiting for a writer on this rank when publish returned.
  std::size_t queued_images = 0;
  /// Bytes of images this rank holds for output when publish returned.
  std::uint64_t queued_bytes = 0;
  /// Bytes vismo holds on this rank when publish returned: queued_bytes plus
  /// the image-sized buffers and survey tables kept for the next frame
  /// (up to 512 MiB; release_composite_buffers() frees them). Block tables,
  /// ray queues and batches of a render are freed when it ends.
  std::uint64_t held_bytes = 0;
  /// Bytes of the registered fields' values on this rank (interior and
  /// ghost nodes), to set held_bytes against.
  std::uint64_t field_bytes = 0;
};

/// How serious a log message is.
enum class LogLevel { info, warning };
/// Receives the renderer's messages (a configuration edit that did not
/// parse, a reload, a write error met in the destructor). Called on the
/// thread that calls the renderer.
using LogCallback = std::function<void(LogLevel, const std::string&)>;

/// Renders the configured scenes of a running simulation.
///
/// Threads: every member function must be called from one thread at a time
/// (with MPI, the thread that may call MPI); a call entered while another
/// runs throws vismo::Error. The renderer may be handed from one thread to
/// another between calls. Images are encoded and written on writer threads
/// of its own.
///
/// Arrays: the registered views are read only during publish(). While it
/// runs the simulation must not change or free them; once it returns they
/// are the simulation's again (queued output holds copies of the images, not
/// of the fields). add_field() again when arrays move.
///
/// Collectives: with a communicator, the constructor, publish() and close()
/// are collective (every rank calls them with the same arguments, in the
/// same order); due() and add_field() never communicate.
class Renderer {
 public:
  /// One process. Throws ConfigError for a bad configuration.
  explicit Renderer(const ConfigSource& source);
  /// Collective over `comm`, which must outlive the renderer: rank 0 reads a
  /// file source and every rank parses the same text, so every rank throws
  /// the same ConfigError.
  Renderer(Communicator& comm, const ConfigSource& source);
  /// Waits for pending output (as close(), but never throws: a failure is
  /// passed to the log callback).
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Registers (or replaces) this rank's blocks of field `name`, the name the
  /// configuration uses. Views only: nothing is copied. Every field must
  /// have the same number of blocks, block b of each sharing one grid; a
  /// rank may hold no blocks. Throws InvalidArgument naming the field.
  void add_field(const std::string& name, const std::vector<AnyField>& blocks);

  /// Whether any scene's trigger may fire at (step, time): the same answer on
  /// every rank, without communication. A scene triggered by a field
  /// condition is due at each step its cadence allows; publish() then
  /// evaluates the condition.
  bool due(std::int64_t step, double time) const;

  /// Renders every scene whose trigger fires from each of its views and hands
  /// the images to the writers. First re-reads a changed configuration file
  /// (an edit that does not parse keeps the last good configuration and is
  /// logged once), and rethrows, on every rank, a write error of an earlier
  /// image (vismo::Error naming the path). Throws vismo::Error naming the
  /// scene, view or field on bad input.
  PublishReport publish(std::int64_t step, double time);

  /// Waits until every queued image is written; throws (on every rank) the
  /// first write error not yet reported. Publishing after close() is allowed.
  void close();

  /// Replaces the log callback (default: warnings to stderr on rank 0).
  void set_log(LogCallback log);

  /// Text of the configuration in use (the last good one).
  const std::string& configuration_text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vismo
