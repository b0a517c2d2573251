// The entry points of vismo.h that need no MPI: version, one-process
// renderers, fields, due, publish, close and destroy.
#include <string>
#include <vector>

#include "block_view.hpp"
#include "guarded_call.hpp"
#include "renderer_handle.hpp"
#include "vismo/version.hpp"

namespace vismo::detail {

void create_renderer(std::unique_ptr<Communicator> comm, const ConfigSource& source, vismo_renderer** out) {
  if (out == nullptr) throw InvalidArgument("vismo_create: the renderer pointer is null");
  *out = nullptr;
  auto handle = std::make_unique<vismo_renderer>();
  handle->comm = std::move(comm);
  handle->renderer =
      handle->comm ? std::make_unique<Renderer>(*handle->comm, source) : std::make_unique<Renderer>(source);
  *out = handle.release();
}

vismo::Renderer& renderer_of(vismo_renderer* handle, const char* call) {
  if (handle == nullptr || !handle->renderer)
    throw InvalidArgument(std::string(call) + ": the renderer is null");
  return *handle->renderer;
}

const vismo::Renderer& renderer_of(const vismo_renderer* handle, const char* call) {
  if (handle == nullptr || !handle->renderer)
    throw InvalidArgument(std::string(call) + ": the renderer is null");
  return *handle->renderer;
}

const char* required_text(const char* text, const char* what) {
  if (text == nullptr) throw InvalidArgument(std::string(what) + " is null");
  return text;
}

// The body of vismo_add_field and vismo_add_field_placed (null `placements`:
// blocks without a place in the global grid).
void add_blocks(vismo_renderer* renderer, const char* call, const char* name, const vismo_block* blocks,
                const vismo_block_placement* placements, int block_count) {
  vismo::Renderer& r = renderer_of(renderer, call);
  const std::string field = required_text(name, (std::string(call) + ": the field name").c_str());
  if (block_count < 0 || (block_count > 0 && blocks == nullptr))
    throw vismo::InvalidArgument("field '" + field + "': " + call + " got " + std::to_string(block_count) +
                                 " blocks" + (blocks == nullptr ? " and a null block array" : ""));
  std::vector<vismo::AnyField> views;
  views.reserve(static_cast<std::size_t>(block_count));
  for (int b = 0; b < block_count; ++b)
    views.push_back(block_view(blocks[b], placements == nullptr ? nullptr : &placements[b], field));
  r.add_field(field, views);
}

}  // namespace vismo::detail

using namespace vismo::detail;

extern "C" {

const char* vismo_version(int* major, int* minor, int* patch) {
  if (major != nullptr) *major = VISMO_VERSION_MAJOR;
  if (minor != nullptr) *minor = VISMO_VERSION_MINOR;
  if (patch != nullptr) *patch = VISMO_VERSION_PATCH;
  return VISMO_VERSION_STRING;
}

vismo_status vismo_create_from_file(const char* path, vismo_renderer** renderer) {
  return guarded_call([&] {
    create_renderer(nullptr,
                    vismo::ConfigSource::file(required_text(path, "vismo_create_from_file: the path")),
                    renderer);
  });
}

vismo_status vismo_create_from_text(const char* yaml, vismo_renderer** renderer) {
  return guarded_call([&] {
    create_renderer(nullptr,
                    vismo::ConfigSource::text(required_text(yaml, "vismo_create_from_text: the text")),
                    renderer);
  });
}

vismo_status vismo_add_field(vismo_renderer* renderer, const char* name, const vismo_block* blocks,
                             int block_count) {
  return guarded_call([&] { add_blocks(renderer, "vismo_add_field", name, blocks, nullptr, block_count); });
}

vismo_status vismo_add_field_placed(vismo_renderer* renderer, const char* name, const vismo_block* blocks,
                                    const vismo_block_placement* placements, int block_count) {
  return guarded_call(
      [&] { add_blocks(renderer, "vismo_add_field_placed", name, blocks, placements, block_count); });
}

vismo_status vismo_due(const vismo_renderer* renderer, int64_t step, double time, int* due) {
  return guarded_call([&] {
    const vismo::Renderer& r = renderer_of(renderer, "vismo_due");
    if (due == nullptr) throw vismo::InvalidArgument("vismo_due: the result pointer is null");
    *due = r.due(step, time) ? 1 : 0;
  });
}

vismo_status vismo_publish(vismo_renderer* renderer, int64_t step, double time, int* image_count) {
  return guarded_call([&] {
    const vismo::PublishReport report = renderer_of(renderer, "vismo_publish").publish(step, time);
    if (image_count != nullptr) *image_count = static_cast<int>(report.images.size());
  });
}

vismo_status vismo_close(vismo_renderer* renderer) {
  return guarded_call([&] { renderer_of(renderer, "vismo_close").close(); });
}

vismo_status vismo_destroy(vismo_renderer* renderer) {
  if (renderer == nullptr) return VISMO_OK;
  // close() reports a pending write error, which the destructor would only log.
  const vismo_status status = guarded_call([&] { renderer->renderer->close(); });
  delete renderer;
  return status;
}

}  // extern "C"
