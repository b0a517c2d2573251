// SurveyCache: a survey made from another level set's table (the marks and
// bounds derived from it) is the one pass's survey of those levels, bit for
// bit, whatever was surveyed before it; the automatic volume step's
// gradient is made once for the views of a publish.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "frame/survey_cache.hpp"
#include "spheres.hpp"
#include "vismo/detail/shared_surveys.hpp"
#include "vismo/render.hpp"

namespace {

using vismo::FieldView;
using vismo::detail::BlockTable;
using vismo::detail::CellMarks;
using vismo::detail::LevelSurvey;
using vismo::detail::SurveyCache;

bool same_bits(const float* a, const float* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }

void expect_survey_of(const LevelSurvey& got, const FieldView<float>& view, int edge, const std::vector<float>& levels,
                      bool differences, bool second) {
  CellMarks marks;
  float max_difference[3] = {0, 0, 0}, seconds[3] = {0, 0, 0};
  const BlockTable want =
      vismo::detail::survey_active_cells(view, edge, levels.data(), static_cast<int>(levels.size()), marks,
                                         differences || second ? max_difference : nullptr, second ? seconds : nullptr);
  ASSERT_NE(got.table, nullptr);
  ASSERT_NE(got.active_cells, nullptr);
  ASSERT_EQ(got.table->size(), want.size());
  EXPECT_TRUE(same_bits(got.table->min.data(), want.min.data(), want.size()));
  EXPECT_TRUE(same_bits(got.table->max.data(), want.max.data(), want.size()));
  EXPECT_TRUE(*got.active_cells == marks);
  EXPECT_TRUE(same_bits(got.max_difference, max_difference, 3));
  EXPECT_TRUE(same_bits(got.second, seconds, 3));
}

TEST(SurveyCache, SurveysFromAnotherLevelSetsTableAreThoseOfTheOnePass) {
  const vismo::spheres::Params params = vismo::spheres::with_size(41, 2, 0.9);
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  const FieldView<float> view = vismo::spheres::subdomain_view(values, params, 0);
  SurveyCache cache;
  const std::vector<float> first = {1.0f}, second_set = {0.7f, 1.3f}, none = {};
  // The first survey makes the table; the others take it.
  expect_survey_of(cache.level_survey(view, 4, first.data(), 1, true, true, 1, nullptr, nullptr), view, 4, first, true,
                   true);
  expect_survey_of(cache.level_survey(view, 4, second_set.data(), 2, true, true, 2, nullptr, nullptr), view, 4,
                   second_set, true, true);
  expect_survey_of(cache.level_survey(view, 4, second_set.data(), 2, true, false, 1, nullptr, nullptr), view, 4,
                   second_set, true, false);
  expect_survey_of(cache.level_survey(view, 4, none.data(), 0, false, false, 1, nullptr, nullptr), view, 4, none,
                   false, false);
  // Another macro cell size is surveyed afresh.
  expect_survey_of(cache.level_survey(view, 3, second_set.data(), 2, true, true, 1, nullptr, nullptr), view, 3,
                   second_set, true, true);
}

// A bump over a sphere subdomain, stepped automatically, rendered from two
// views sharing `cache`: each view's step is that of a render without it.
struct SharedViews {
  const vismo::spheres::Params params = vismo::spheres::with_size(41, 2, 0.9);
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  const std::vector<vismo::FieldSet> blocks = {{vismo::spheres::subdomain_view(values, params, 0)}};
  const vismo::Colormap colors{{{0.0, {0.9f, 0.5f, 0.2f}}, {1.0, {0.2f, 0.6f, 1.0f}}}};
  vismo::Scene scene;
  SurveyCache cache;

  explicit SharedViews(bool shading) {
    scene.width = 48;
    scene.height = 32;
    scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(1.0, 0.1, 6.0, colors, 0.0, 2.0), shading};
    scene.options.volume_step = vismo::kAutomaticVolumeStep;
  }
  void render_views() {
    const float alone = vismo::render_blocks(blocks, scene).stats.step;
    for (const vismo::Vec3d eye : {vismo::Vec3d{0.5, 0.5, 3.0}, vismo::Vec3d{3.0, 0.5, 0.5}}) {
      scene.camera = vismo::Camera::perspective(eye, {0.5, 0.5, 0.5}, {0, 1, 0}, 40);
      EXPECT_EQ(render(), alone);
    }
  }
  float render() {
    const auto ignore = [](const vismo::detail::FrameBand&, vismo::Image) {};
    return vismo::detail::render_blocks_sharing(blocks, scene, cache, ignore).stats.step;
  }
};

// Every view (and scene) of a publish that steps its volume automatically
// over the same array and extinction support takes the one gradient pass,
// and steps as a render without the store does; another support makes its
// own.
TEST(SurveyCache, ViewsOfAPublishShareTheAutomaticStepsGradient) {
  SharedViews views(false);
  views.render_views();
  EXPECT_EQ(views.cache.gradient_passes(), 1);
  EXPECT_EQ(views.cache.normal_turn_passes(), 0);  // unshaded: no normals' pass
  views.scene.volume->transfer = vismo::TransferFunction::gaussian(0.8, 0.1, 6.0, views.colors, 0.0, 2.0);
  views.render();
  EXPECT_EQ(views.cache.gradient_passes(), 2);
}

// Shaded, the normals' pass is shared the same way.
TEST(SurveyCache, ViewsOfAPublishShareTheShadedStepsNormalTurn) {
  SharedViews views(true);
  views.render_views();
  EXPECT_EQ(views.cache.normal_turn_passes(), 1);
  EXPECT_EQ(views.cache.gradient_passes(), 1);
}

}  // namespace
