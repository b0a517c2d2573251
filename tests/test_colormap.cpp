// Colormaps: the built-in maps against published values, interpolation
// between non-equidistant stops, steps, clamping, NaN, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vismo/colormap.hpp"
#include "vismo/error.hpp"

namespace {

using vismo::Color;
using vismo::Colormap;
using vismo::ColorStop;

constexpr float kOneLevel = 1.0f / 255.0f;

void expect_color_near(Color got, Color want, float tolerance, const std::string& what) {
  EXPECT_NEAR(got.r, want.r, tolerance) << what;
  EXPECT_NEAR(got.g, want.g, tolerance) << what;
  EXPECT_NEAR(got.b, want.b, tolerance) << what;
}

struct PublishedSample {
  int index;  // of the map's 256-entry table
  Color color;
};

// Entries of matplotlib's 256-entry tables, between and at the stops.
TEST(NamedColormaps, ViridisWithinOneLevelOfThePublishedTable) {
  const Colormap map = Colormap::named("viridis");
  const PublishedSample samples[] = {{0, {0.267004f, 0.004874f, 0.329415f}},   {20, {0.283197f, 0.115680f, 0.436115f}},
                                     {50, {0.255645f, 0.260703f, 0.528312f}},  {100, {0.166617f, 0.463708f, 0.558119f}},
                                     {128, {0.127568f, 0.566949f, 0.550556f}}, {170, {0.208030f, 0.718701f, 0.472873f}},
                                     {230, {0.741388f, 0.873449f, 0.149561f}}, {255, {0.993248f, 0.906157f, 0.143936f}}};
  for (const PublishedSample& s : samples)
    expect_color_near(map.at(s.index / 255.0), s.color, kOneLevel, "viridis entry " + std::to_string(s.index));
}

TEST(NamedColormaps, PlasmaWithinOneLevelOfThePublishedTable) {
  const Colormap map = Colormap::named("plasma");
  const PublishedSample samples[] = {{0, {0.050383f, 0.029803f, 0.527975f}},   {50, {0.411580f, 0.000577f, 0.657730f}},
                                     {100, {0.683758f, 0.156278f, 0.571660f}}, {128, {0.798216f, 0.280197f, 0.469538f}},
                                     {170, {0.928329f, 0.472975f, 0.326067f}}, {230, {0.988648f, 0.809579f, 0.145357f}},
                                     {255, {0.940015f, 0.975158f, 0.131326f}}};
  for (const PublishedSample& s : samples)
    expect_color_near(map.at(s.index / 255.0), s.color, kOneLevel, "plasma entry " + std::to_string(s.index));
}

TEST(NamedColormaps, CoolwarmRunsFromMorelandsBlueThroughGreyToRed) {
  const Colormap map = Colormap::named("coolwarm");
  // The end points Moreland gives in sRGB bytes, and his near-white middle.
  expect_color_near(map.at(0.0), {59 / 255.0f, 76 / 255.0f, 192 / 255.0f}, kOneLevel, "cool end");
  expect_color_near(map.at(1.0), {180 / 255.0f, 4 / 255.0f, 38 / 255.0f}, kOneLevel, "warm end");
  expect_color_near(map.at(0.5), {221 / 255.0f, 221 / 255.0f, 221 / 255.0f}, kOneLevel, "middle");
  // Diverging: blue dominates below the middle, red above.
  for (double u : {0.1, 0.25, 0.4}) EXPECT_GT(map.at(u).b, map.at(u).r) << u;
  for (double u : {0.6, 0.75, 0.9}) EXPECT_GT(map.at(u).r, map.at(u).b) << u;
}

TEST(NamedColormaps, GreyIsLinearFromBlackToWhiteAndGrayIsTheSame) {
  for (const char* name : {"grey", "gray"}) {
    const Colormap map = Colormap::named(name);
    for (double u : {0.0, 0.25, 0.7, 1.0}) {
      const float v = static_cast<float>(u);
      expect_color_near(map.at(u), {v, v, v}, 1e-6f, std::string(name) + " at " + std::to_string(u));
    }
  }
}

TEST(NamedColormaps, NamesListEveryMapInHelpOrderAndEachLoads) {
  const std::vector<std::string> names = vismo::colormap_names();
  ASSERT_EQ(names, (std::vector<std::string>{"grey", "viridis", "plasma", "coolwarm"}));
  for (const std::string& n : names) EXPECT_GE(Colormap::named(n).stops().size(), 2u) << n;
}

TEST(NamedColormaps, UnknownNameIsNamedWithTheKnownOnes) {
  try {
    Colormap::named("jet");
    FAIL() << "expected InvalidArgument";
  } catch (const vismo::InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("colormap 'jet'"), std::string::npos) << what;
    EXPECT_NE(what.find("viridis"), std::string::npos) << what;
    EXPECT_NE(what.find("coolwarm"), std::string::npos) << what;
  }
}

TEST(ColormapStops, NonEquidistantStopsInterpolateWithinTheirSegment) {
  const Colormap map({{0.0, {0, 0, 0}}, {0.2, {1, 0, 0}}, {1.0, {1, 1, 1}}});
  expect_color_near(map.at(0.1), {0.5f, 0, 0}, 1e-6f, "first segment");
  expect_color_near(map.at(0.2), {1, 0, 0}, 1e-6f, "on the stop");
  expect_color_near(map.at(0.6), {1, 0.5f, 0.5f}, 1e-6f, "second segment");
}

TEST(ColormapStops, EqualPositionsMakeAStep) {
  const Colormap map({{0.0, {0, 0, 1}}, {0.5, {0, 0, 1}}, {0.5, {1, 0, 0}}, {1.0, {1, 0, 0}}});
  expect_color_near(map.at(0.4999), {0, 0, 1}, 1e-6f, "below the step");
  expect_color_near(map.at(0.5), {1, 0, 0}, 1e-6f, "at the step: the later stop");
  expect_color_near(map.at(0.5001), {1, 0, 0}, 1e-6f, "above the step");
}

TEST(ColormapStops, ClampsOutsideTheUnitIntervalAndMapsNanToZero) {
  const Colormap map({{0.25, {0.2f, 0.3f, 0.4f}}, {0.75, {0.6f, 0.7f, 0.8f}}});
  expect_color_near(map.at(-3.0), {0.2f, 0.3f, 0.4f}, 0, "below 0");
  expect_color_near(map.at(0.1), {0.2f, 0.3f, 0.4f}, 0, "before the first stop");
  expect_color_near(map.at(0.9), {0.6f, 0.7f, 0.8f}, 0, "after the last stop");
  expect_color_near(map.at(7.0), {0.6f, 0.7f, 0.8f}, 0, "above 1");
  expect_color_near(map.at(std::numeric_limits<double>::infinity()), {0.6f, 0.7f, 0.8f}, 0, "+inf");
  expect_color_near(map.at(std::nan("")), {0.2f, 0.3f, 0.4f}, 0, "NaN");
  const Colormap single(std::vector<ColorStop>{{0.5, {0.1f, 0.2f, 0.3f}}});
  expect_color_near(single.at(0.9), {0.1f, 0.2f, 0.3f}, 0, "one stop is constant");
}

void expect_stop_error(std::vector<ColorStop> stops, const std::string& key) {
  try {
    Colormap map(std::move(stops));
    FAIL() << "expected InvalidArgument naming " << key;
  } catch (const vismo::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(ColormapStops, BadStopsAreNamed) {
  expect_stop_error({}, "at least one control point");
  expect_stop_error({{0.0, {0, 0, 0}}, {1.5, {1, 1, 1}}}, "colormap stop 1");
  expect_stop_error({{0.6, {0, 0, 0}}, {0.4, {1, 1, 1}}}, "colormap stop 1");
  expect_stop_error({{std::nan(""), {0, 0, 0}}}, "colormap stop 0");
  expect_stop_error({{0.0, {0, 0, 0}}, {1.0, {std::nanf(""), 1, 1}}}, "colormap stop 1");
  expect_stop_error({{0.0, {-0.5f, 0, 0}}}, "colormap stop 0");
}

}  // namespace
