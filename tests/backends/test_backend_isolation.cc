// A render runs the code of the backend it names and no other's: with
// options.backend scalar no Highway function is called, for any kind of
// scene. Every Highway entry point of the library is an HWY_DYNAMIC_DISPATCH
// (backends/highway), and the first dispatch after
// hwy::GetChosenTarget().DeInit() initialises the chosen target (Highway's
// own hook for this check: ChosenTarget::IsInitialized), so a scalar render
// that reached Highway code by any path leaves it initialised.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hwy/targets.h"
#include "sphere_renders.hpp"
#include "vismo/render.hpp"

namespace {

using vismo::Backend;

// The scene kinds whose stages differ: isosurfaces alone (survey, ray
// queue, run search, iso marcher), an opaque slice over them (slice
// samples), a volume and a mixed scene (the scene marcher and its survey).
enum class Kind { isosurfaces, opaque_slice, volume, mixed };

vismo::Scene scene_of(const vismo_test::SphereScene& data, Kind kind, Backend backend) {
  vismo::Scene scene = data.scene("oblique", backend, 2, 64);
  vismo::Slice slice;
  slice.plane = vismo::Plane{{1.0, 0.5, 0.5}, {1.0, 0.2, 0.0}};
  slice.colormap = vismo::Colormap::named("viridis");
  const vismo::Volume volume{"", vismo::TransferFunction::gaussian(1.0, 0.2, 20.0, vismo::Colormap::named("viridis"),
                                                                   0.0, 2.0),
                             true};
  switch (kind) {
    case Kind::isosurfaces: break;
    case Kind::opaque_slice: scene.slices.push_back(slice); break;
    case Kind::volume:
      scene.isosurfaces.clear();
      scene.volume = volume;
      break;
    case Kind::mixed:
      scene.volume = volume;
      slice.opacity = 0.5f;
      scene.slices.push_back(slice);
      break;
  }
  return scene;
}

// Whether a render of `kind` with `backend` dispatched to any Highway target.
bool dispatches_to_highway(Kind kind, Backend backend) {
  const vismo_test::SphereScene data;
  const vismo::Scene scene = scene_of(data, kind, backend);
  hwy::GetChosenTarget().DeInit();
  const vismo::RenderResult result = vismo::render_blocks(data.blocks, scene);
  EXPECT_EQ(result.stats.backend, vismo::backend_name(backend));
  EXPECT_GT(result.stats.rays_queued + result.stats.slice_pixels, 0u) << "the scene drew nothing";
  return hwy::GetChosenTarget().IsInitialized();
}

class BackendIsolation : public ::testing::TestWithParam<Kind> {};

TEST_P(BackendIsolation, ScalarRendersCallNoHighwayCode) {
  EXPECT_FALSE(dispatches_to_highway(GetParam(), Backend::scalar));
}

// The hook itself: a Highway render does dispatch, so the check above can fail.
TEST_P(BackendIsolation, HighwayRendersDispatch) {
  EXPECT_TRUE(dispatches_to_highway(GetParam(), Backend::highway));
}

INSTANTIATE_TEST_SUITE_P(SceneKinds, BackendIsolation,
                         ::testing::Values(Kind::isosurfaces, Kind::opaque_slice, Kind::volume, Kind::mixed),
                         [](const ::testing::TestParamInfo<Kind>& kind) {
                           switch (kind.param) {
                             case Kind::isosurfaces: return std::string("isosurfaces");
                             case Kind::opaque_slice: return std::string("opaque_slice");
                             case Kind::volume: return std::string("volume");
                             case Kind::mixed: return std::string("mixed");
                           }
                           return std::string("unknown");
                         });

}  // namespace
