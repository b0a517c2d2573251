// write_image(): OpenImageIO and its ~250 shared libraries (codecs, GUI and
// video stacks among them) are loaded only when a process first writes an
// image, from the module libvismo_image_io next to libvismo. Ranks that
// never write (all but rank 0 of a distributed render) and every test that
// only renders start without them: loading them costs most of a second per
// process (docs/architecture.md, "Image output as a module").
#include "vismo/image_io.hpp"

#include <string>

#include "vismo/error.hpp"

#ifdef VISMO_IMAGE_IO_BUILTIN
#include "image_io_oiio.hpp"
#else
#include <dlfcn.h>

#include <mutex>
#include <system_error>
#include <thread>

#include "image_io_oiio.hpp"
#endif

namespace vismo {
namespace {

#ifndef VISMO_IMAGE_IO_BUILTIN
constexpr const char* kModuleName = "libvismo_image_io.so";

// The directory this library was loaded from, with a trailing slash ("" if unknown).
std::string own_directory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_directory), &info) == 0 || info.dli_fname == nullptr) return {};
  const std::string file = info.dli_fname;
  const std::size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

struct LoadedWriter {
  VismoImageIoWrite write = nullptr;
  VismoImageIoWriteBytes write_bytes = nullptr;
  std::string error;
};

// Next to libvismo first (build and install trees alike), then the loader's search path.
LoadedWriter load_writer() {
  LoadedWriter loaded;
  std::string tried;
  for (const std::string& candidate : {own_directory() + kModuleName, std::string(kModuleName)}) {
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + candidate + ": " + (why != nullptr ? why : "not loadable");
      continue;
    }
    loaded.write = reinterpret_cast<VismoImageIoWrite>(dlsym(handle, "vismo_image_io_write"));
    loaded.write_bytes = reinterpret_cast<VismoImageIoWriteBytes>(dlsym(handle, "vismo_image_io_write_bytes"));
    if (loaded.write != nullptr && loaded.write_bytes != nullptr) return loaded;
    loaded = LoadedWriter{};
    tried += "\n  " + candidate + ": no entry points vismo_image_io_write and vismo_image_io_write_bytes";
  }
  loaded.error = std::string("write_image: cannot load the image writer module ") + kModuleName + tried;
  return loaded;
}

// At namespace scope, so that they outlive `background` below (destroyed
// in reverse order): a background load still running at exit is joined
// before the writer it fills is destroyed.
std::once_flag writer_once;
LoadedWriter loaded_writer;

// Concurrent callers wait in call_once for the one load, so a write that
// comes while the background load runs waits for it rather than loading twice.
const LoadedWriter& writer() {
  std::call_once(writer_once, [] { loaded_writer = load_writer(); });
  return loaded_writer;
}

struct BackgroundLoad {
  std::once_flag started;
  std::thread thread;
  ~BackgroundLoad() {
    if (thread.joinable()) thread.join();
  }
};
BackgroundLoad background;
#endif

}  // namespace

void load_image_writer() {
#ifndef VISMO_IMAGE_IO_BUILTIN
  const LoadedWriter& loaded = writer();
  if (loaded.write == nullptr) throw IoError(loaded.error);
#endif
}

void load_image_writer_in_background() {
#ifndef VISMO_IMAGE_IO_BUILTIN
  std::call_once(background.started, [] {
    try {
      background.thread = std::thread([] {
        // A failure is kept in loaded_writer and reported by the first write.
        try {
          writer();
        } catch (...) {
        }
      });
    } catch (const std::system_error&) {
      // No thread to spare: the first write loads the writer itself.
    }
  });
#endif
}

void write_image(const Image& image, const std::string& path, const ImageWriteOptions& options) {
  if (image.pixel_count() == 0) throw InvalidArgument("write_image: the image is empty ('" + path + "')");
#ifdef VISMO_IMAGE_IO_BUILTIN
  detail::write_image_oiio(image, path, options);
#else
  const LoadedWriter& loaded = writer();
  if (loaded.write == nullptr) throw IoError(loaded.error + " (writing '" + path + "')");
  loaded.write(image, path, options);
#endif
}

void detail::write_image_bytes(const ImageBytes& pixels, const std::string& path, const ImageWriteOptions& options) {
  if (pixels.bytes.empty()) throw InvalidArgument("write_image: the image is empty ('" + path + "')");
#ifdef VISMO_IMAGE_IO_BUILTIN
  detail::write_image_bytes_oiio(pixels, path, options);
#else
  const LoadedWriter& loaded = writer();
  if (loaded.write_bytes == nullptr) throw IoError(loaded.error + " (writing '" + path + "')");
  loaded.write_bytes(pixels, path, options);
#endif
}

}  // namespace vismo
