// Looking up compiled backends by id and name.
#include "backends.hpp"

#include <algorithm>
#include <vector>

#include "vismo/error.hpp"
#include "vismo/render.hpp"

#ifndef VISMO_DEFAULT_BACKEND
#define VISMO_DEFAULT_BACKEND scalar
#endif

namespace vismo {

namespace {

std::vector<const detail::BackendEntry*> compiled_backends() {
  std::vector<const detail::BackendEntry*> all{&detail::scalar_backend()};
#if defined(VISMO_HAVE_HIGHWAY)
  all.push_back(&detail::highway_backend());
#endif
#if defined(VISMO_HAVE_VE)
  all.push_back(&detail::ve_backend());
#endif
  return all;
}

Backend configured_default() {
  const Backend wanted = Backend::VISMO_DEFAULT_BACKEND;
  for (const auto* e : compiled_backends())
    if (e->id == wanted) return wanted;
  return Backend::scalar;
}

}  // namespace

const detail::BackendEntry* detail::find_backend(Backend backend) {
  if (backend == Backend::automatic) backend = configured_default();
  for (const auto* e : compiled_backends())
    if (e->id == backend) return e;
  return nullptr;
}

#if !defined(VISMO_HAVE_HIGHWAY)
RowRaySetup detail::row_ray_setup() { return &setup_row_rays; }
ActiveRunSearch detail::active_run_search() { return &next_active_runs; }
SurveyRowsFloat detail::rows_survey() { return &survey_rows_float; }
BoxDifferencesFloat detail::box_differences() { return &box_differences_float; }
#endif

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::automatic: return "auto";
    case Backend::scalar: return "scalar";
    case Backend::highway: return "highway";
    case Backend::ve: return "ve";
  }
  return "unknown";
}

Backend parse_backend(const std::string& name) {
  for (Backend b : {Backend::automatic, Backend::scalar, Backend::highway, Backend::ve})
    if (name == backend_name(b)) return b;
  throw InvalidArgument("backend: unknown name '" + name + "' (expected auto, scalar, highway or ve)");
}

std::vector<Backend> available_backends() {
  std::vector<Backend> out{configured_default()};
  for (const auto* e : compiled_backends())
    if (e->id != out.front()) out.push_back(e->id);
  return out;
}

}  // namespace vismo
