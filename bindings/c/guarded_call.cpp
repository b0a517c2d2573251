// The exceptions of vismo mapped onto the C interface's status codes, and
// the per-thread message behind vismo_last_error().
#include "guarded_call.hpp"

#include <exception>
#include <new>

#include "vismo/error.hpp"
#include "vismo/renderer.hpp"

namespace vismo::detail {
namespace {

std::string& last_error_message() {
  thread_local std::string message;
  return message;
}

}  // namespace

vismo_status fail(vismo_status status, const std::string& message) {
  try {
    last_error_message() = message;
  } catch (...) {
    // No room for the message: the status still says what went wrong.
  }
  return status;
}

vismo_status fail_with_current_exception() {
  try {
    throw;
  } catch (const ConfigError& e) {
    return fail(VISMO_ERROR_CONFIG, e.what());
  } catch (const InvalidArgument& e) {
    return fail(VISMO_ERROR_INVALID_ARGUMENT, e.what());
  } catch (const IoError& e) {
    return fail(VISMO_ERROR_IO, e.what());
  } catch (const std::bad_alloc&) {
    return fail(VISMO_ERROR_RUNTIME, "vismo: out of memory");
  } catch (const std::exception& e) {
    return fail(VISMO_ERROR_RUNTIME, e.what());
  } catch (...) {
    return fail(VISMO_ERROR_RUNTIME, "vismo: an unknown exception");
  }
}

}  // namespace vismo::detail

extern "C" const char* vismo_last_error(void) { return vismo::detail::last_error_message().c_str(); }
