// The smallest end-to-end render: two spheres hit, background elsewhere.
#include <gtest/gtest.h>

#include <cmath>

#include "spheres.hpp"
#include "vismo/vismo.hpp"

TEST(Smoke, TwoSpheresFrontView) {
  vismo::spheres::Params p;
  p.n = 24;
  const std::vector<float> values = vismo::spheres::make_subdomain(p);
  const std::vector<vismo::AnyField> blocks = vismo::spheres::subdomain_views(values, p);
  const vismo::Scene scene = vismo::spheres::surface_scene(p, "front", 64, 32);
  const vismo::RenderResult r = vismo::render_blocks(blocks, scene);
  // Centre of the left sphere is hit, the image corner is background.
  const std::size_t centre = r.image.index(16, 16), corner = r.image.index(0, 0);
  EXPECT_TRUE(std::isfinite(r.image.depth()[centre]));
  EXPECT_FALSE(std::isfinite(r.image.depth()[corner]));
  EXPECT_GT(r.image.rgba()[4 * centre], 0.5f);
  EXPECT_EQ(r.image.rgba()[4 * corner], 0.0f);
}
