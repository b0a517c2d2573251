// FieldView: zero-copy float and double views, strides, ghost layers, input validation, and that every
// layout of the same values renders the same image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "image_compare.hpp"
#include "vismo/vismo.hpp"

namespace {

using vismo::Dims3;
using vismo::FieldLayout;
using vismo::FieldView;
using vismo::Strides3;
using vismo::Vec3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A deliberately non-cubic grid with unequal spacings and an offset origin, so that swapped axes or
// strides show up. The field is an ellipsoidal distance; its level-0.3 surface stays at least 2.7
// voxels inside every face, so samples that touch ghost nodes (within one voxel of a face) never decide
// a crossing, a refined hit or a normal.
const Dims3 kDims{21, 17, 15};
const Vec3d kOrigin{-0.3, 0.2, 1.1};
const Vec3d kSpacing{0.05, 0.06, 0.07};
const Vec3d kCentre = kOrigin + Vec3d{0.5, 0.48, 0.49};  // the middle of the box
constexpr double kLevel = 0.3;

Vec3d node_position(std::int64_t i, std::int64_t j, std::int64_t k) {
  return kOrigin + Vec3d{i * kSpacing.x, j * kSpacing.y, k * kSpacing.z};
}

double analytic(Vec3d p) {
  const Vec3d q = p - kCentre;
  return std::sqrt(q.x * q.x + (q.y / 0.8) * (q.y / 0.8) + (q.z / 0.9) * (q.z / 0.9));
}

// Values of nodes (-ghost .. dims+ghost-1) stored at element offset(i, j, k) of a buffer of `elements`;
// elements no node maps to (padding) hold `filler`.
template <class T>
std::vector<T> make_storage(
    int ghost, std::size_t elements, double filler,
    const std::function<std::ptrdiff_t(std::int64_t, std::int64_t, std::int64_t)>& offset) {
  std::vector<T> data(elements, static_cast<T>(filler));
  for (std::int64_t k = -ghost; k < kDims.z + ghost; ++k)
    for (std::int64_t j = -ghost; j < kDims.y + ghost; ++j)
      for (std::int64_t i = -ghost; i < kDims.x + ghost; ++i) {
        // Values are rounded to float first so that float and double storage hold identical numbers.
        const float v = static_cast<float>(analytic(node_position(i, j, k)));
        data[static_cast<std::size_t>(offset(i, j, k))] = static_cast<T>(v);
      }
  return data;
}

std::size_t contiguous_index(std::int64_t i, std::int64_t j, std::int64_t k, int ghost) {
  const std::int64_t ax = kDims.x + 2 * ghost, ay = kDims.y + 2 * ghost;
  return static_cast<std::size_t>((i + ghost) + ax * ((j + ghost) + ay * (k + ghost)));
}

std::vector<float> contiguous_floats() {
  return make_storage<float>(
      0, static_cast<std::size_t>(kDims.x * kDims.y * kDims.z), 0.0,
      [](auto i, auto j, auto k) { return static_cast<std::ptrdiff_t>(contiguous_index(i, j, k, 0)); });
}

vismo::Scene test_scene() {
  vismo::Scene scene;
  scene.isosurfaces.push_back({kLevel});
  scene.width = 96;
  scene.height = 64;
  scene.camera = vismo::Camera::perspective(kCentre + Vec3d{0.45, 0.35, 0.8}, kCentre, {0, 1, 0}, 35.0);
  scene.options.threads = 1;
  scene.options.store_normals = true;
  return scene;
}

template <class T>
vismo::Image render_view(const FieldView<T>& view) {
  return vismo::render_blocks({vismo::AnyField{view}}, test_scene()).image;
}

TEST(FieldView, FloatViewPointsAtTheCallersArray) {
  const std::vector<float> data = contiguous_floats();
  const FieldView<float> view(data.data(), kDims, kOrigin, kSpacing);
  EXPECT_EQ(view.first_node(), data.data());
  EXPECT_EQ(&view.first_node()[view.offset(3, 4, 5)], &data[contiguous_index(3, 4, 5, 0)]);
  EXPECT_EQ(view.strides().x, 1);
  EXPECT_EQ(view.strides().y, kDims.x);
  EXPECT_EQ(view.strides().z, kDims.x * kDims.y);
  EXPECT_EQ(view.interior_node_count(), kDims.x * kDims.y * kDims.z);
}

TEST(FieldView, DoubleViewPointsAtTheCallersArray) {
  std::vector<double> data(static_cast<std::size_t>(kDims.x * kDims.y * kDims.z));
  for (std::size_t n = 0; n < data.size(); ++n) data[n] = 0.5 * static_cast<double>(n);
  const FieldView<double> view(data.data(), kDims, kOrigin, kSpacing);
  EXPECT_EQ(view.first_node(), data.data());
  EXPECT_EQ(view(20, 16, 14), data.back());
  // A copy of the view still refers to the same memory, and sees later changes (no snapshot).
  const vismo::AnyField any{view};
  data[contiguous_index(1, 2, 3, 0)] = -7.0;
  EXPECT_EQ(std::get<FieldView<double>>(any).first_node(), data.data());
  EXPECT_EQ(std::get<FieldView<double>>(any)(1, 2, 3), -7.0);
}

TEST(FieldView, BoundsSpanTheInteriorNodes) {
  const std::vector<float> data = contiguous_floats();
  const FieldView<float> view(data.data(), kDims, kOrigin, kSpacing);
  const vismo::Box3 b = view.bounds();
  EXPECT_EQ(b.lo, kOrigin);
  EXPECT_DOUBLE_EQ(b.hi.x, kOrigin.x + 20 * kSpacing.x);
  EXPECT_DOUBLE_EQ(b.hi.y, kOrigin.y + 16 * kSpacing.y);
  EXPECT_DOUBLE_EQ(b.hi.z, kOrigin.z + 14 * kSpacing.z);
}

TEST(FieldView, TransposedStridesAddressEveryNode) {
  // z fastest (a C array indexed [i][j][k]).
  const Strides3 s{kDims.y * kDims.z, kDims.z, 1};
  std::vector<float> data(static_cast<std::size_t>(kDims.x * kDims.y * kDims.z));
  for (std::int64_t i = 0; i < kDims.x; ++i)
    for (std::int64_t j = 0; j < kDims.y; ++j)
      for (std::int64_t k = 0; k < kDims.z; ++k)
        data[static_cast<std::size_t>(i * s.x + j * s.y + k * s.z)] =
            static_cast<float>(i + 100 * j + 10000 * k);
  const FieldView<float> view(data.data(), kDims, kOrigin, kSpacing, FieldLayout{0, s});
  EXPECT_EQ(view.strides().x, s.x);
  for (std::int64_t i = 0; i < kDims.x; ++i)
    for (std::int64_t j = 0; j < kDims.y; ++j)
      for (std::int64_t k = 0; k < kDims.z; ++k)
        ASSERT_EQ(view(i, j, k), static_cast<float>(i + 100 * j + 10000 * k));
}

TEST(FieldView, GhostNodesAreReadableAndBoundsComeFromInteriorNodes) {
  constexpr int kGhost = 2;
  const std::size_t elements = static_cast<std::size_t>((kDims.x + 4) * (kDims.y + 4) * (kDims.z + 4));
  std::vector<float> data(elements);
  for (std::int64_t k = -kGhost; k < kDims.z + kGhost; ++k)
    for (std::int64_t j = -kGhost; j < kDims.y + kGhost; ++j)
      for (std::int64_t i = -kGhost; i < kDims.x + kGhost; ++i)
        data[contiguous_index(i, j, k, kGhost)] =
            static_cast<float>((i + 10) + 100 * (j + 10) + 10000 * (k + 10));
  const FieldView<float> view(data.data(), kDims, kOrigin, kSpacing, FieldLayout{kGhost, {}});
  EXPECT_EQ(view.ghost(), kGhost);
  EXPECT_EQ(view.first_node(), &data[contiguous_index(0, 0, 0, kGhost)]);
  EXPECT_EQ(view(-1, -1, -1), data[contiguous_index(-1, -1, -1, kGhost)]);
  EXPECT_EQ(view(-2, -2, -2), data.front());
  EXPECT_EQ(view(kDims.x + 1, kDims.y + 1, kDims.z + 1), data.back());
  EXPECT_EQ(view(kDims.x, 0, -1), data[contiguous_index(kDims.x, 0, -1, kGhost)]);
  // Default strides cover the allocated extent, interior plus ghosts.
  EXPECT_EQ(view.strides().y, kDims.x + 2 * kGhost);
  EXPECT_EQ(view.strides().z, (kDims.x + 2 * kGhost) * (kDims.y + 2 * kGhost));
  // The block's box is the interior's, ghosts excluded (they belong to the neighbours).
  const vismo::Box3 b = view.bounds();
  EXPECT_EQ(b.lo, kOrigin);
  EXPECT_DOUBLE_EQ(b.hi.x, kOrigin.x + 20 * kSpacing.x);
  EXPECT_EQ(view.interior_node_count(), kDims.x * kDims.y * kDims.z);
}

// --- the same values in different layouts render the same image ---

TEST(FieldViewRender, PlainFloatArrayShowsTheSurface) {
  const std::vector<float> data = contiguous_floats();
  const vismo::Image image = render_view(FieldView<float>(data.data(), kDims, kOrigin, kSpacing));
  // A reference every other layout is compared with must itself show something, and not everything.
  const std::size_t hits = vismo_test::hit_pixels(image);
  EXPECT_GT(hits, image.pixel_count() / 10);
  EXPECT_LT(hits, image.pixel_count() / 2);
}

TEST(FieldViewRender, DoubleArrayOfTheSameValuesIsBitwiseIdentical) {
  // Kernels sample in float; a double holding a float's value converts back exactly, so the image must
  // not change by a bit.
  const std::vector<float> floats = contiguous_floats();
  const std::vector<double> doubles(floats.begin(), floats.end());
  const vismo::Image a = render_view(FieldView<float>(floats.data(), kDims, kOrigin, kSpacing));
  const vismo::Image b = render_view(FieldView<double>(doubles.data(), kDims, kOrigin, kSpacing));
  EXPECT_IMAGES_BITWISE_EQUAL(a, b);
}

TEST(FieldViewRender, DoubleFieldAgreesWithFloatFieldWithinFloatRounding) {
  // A simulation computing the field in double against one computing it in float: the values differ
  // by about one float ulp (~6e-8 relative). The kernels sample in float, so the double view renders as
  // if its values were rounded to float, and hits move by ~1e-7 of the ray length. Measured: max colour
  // difference 4e-6, max depth difference 1e-6 world units (h >= 0.05 here), no coverage change. The
  // bounds leave ~10x margin; at most 0.5% of hit pixels (grazing rays) may flip.
  std::vector<float> floats(static_cast<std::size_t>(kDims.x * kDims.y * kDims.z));
  std::vector<double> doubles(floats.size());
  for (std::int64_t k = 0; k < kDims.z; ++k)
    for (std::int64_t j = 0; j < kDims.y; ++j)
      for (std::int64_t i = 0; i < kDims.x; ++i) {
        const Vec3d p = node_position(i, j, k);
        const Vec3d q = p - kCentre;
        const float qx = static_cast<float>(q.x), qy = static_cast<float>(q.y) / 0.8f,
                    qz = static_cast<float>(q.z) / 0.9f;
        floats[contiguous_index(i, j, k, 0)] = std::sqrt(qx * qx + qy * qy + qz * qz);
        doubles[contiguous_index(i, j, k, 0)] = analytic(p);
      }
  const vismo::Image a = render_view(FieldView<float>(floats.data(), kDims, kOrigin, kSpacing));
  const vismo::Image b = render_view(FieldView<double>(doubles.data(), kDims, kOrigin, kSpacing));
  const vismo_test::ImageDiff d = vismo_test::diff_images(a, b);
  EXPECT_GT(d.rgba_pixels, 0u) << "the two fields should differ in their last bits";
  EXPECT_LE(d.coverage_pixels, vismo_test::hit_pixels(a) / 200) << vismo_test::describe(d, a.width());
  EXPECT_LE(d.max_rgba, 5e-5) << vismo_test::describe(d, a.width());
  EXPECT_LE(d.max_depth, 1e-5) << vismo_test::describe(d, a.width());
}

TEST(FieldViewRender, ArrayWithGhostLayersIsBitwiseIdentical) {
  // Ghost nodes hold the field's continuation; they only enter samples within one voxel of a face, far
  // from the surface, so the image must be identical. A wrong ghost offset would shift every sample.
  constexpr int kGhost = 2;
  const std::size_t elements = static_cast<std::size_t>((kDims.x + 4) * (kDims.y + 4) * (kDims.z + 4));
  const std::vector<float> with_ghosts = make_storage<float>(
      kGhost, elements, kNaN,
      [](auto i, auto j, auto k) { return static_cast<std::ptrdiff_t>(contiguous_index(i, j, k, kGhost)); });
  const std::vector<float> plain = contiguous_floats();
  const vismo::Image a = render_view(FieldView<float>(plain.data(), kDims, kOrigin, kSpacing));
  const vismo::Image c =
      render_view(FieldView<float>(with_ghosts.data(), kDims, kOrigin, kSpacing, FieldLayout{kGhost, {}}));
  EXPECT_IMAGES_BITWISE_EQUAL(a, c);
}

TEST(FieldViewRender, PaddedStridesAreBitwiseIdenticalAndPaddingIsNeverRead) {
  // Rows padded by 3 elements and planes by 2 rows; the padding holds NaN, which would spread into the
  // image if any sample read it.
  const std::ptrdiff_t row = kDims.x + 3, plane = row * (kDims.y + 2);
  const Strides3 s{1, row, plane};
  const std::vector<float> padded =
      make_storage<float>(0, static_cast<std::size_t>(plane * kDims.z), kNaN,
                          [&](auto i, auto j, auto k) { return i + row * j + plane * k; });
  const std::vector<float> plain = contiguous_floats();
  const vismo::Image a = render_view(FieldView<float>(plain.data(), kDims, kOrigin, kSpacing));
  const vismo::Image d =
      render_view(FieldView<float>(padded.data(), kDims, kOrigin, kSpacing, FieldLayout{0, s}));
  EXPECT_IMAGES_BITWISE_EQUAL(a, d);
}

TEST(FieldViewRender, TransposedArrayIsBitwiseIdentical) {
  const Strides3 s{kDims.y * kDims.z, kDims.z, 1};
  const std::vector<float> transposed =
      make_storage<float>(0, static_cast<std::size_t>(kDims.x * kDims.y * kDims.z), kNaN,
                          [&](auto i, auto j, auto k) { return i * s.x + j * s.y + k * s.z; });
  const std::vector<float> plain = contiguous_floats();
  const vismo::Image a = render_view(FieldView<float>(plain.data(), kDims, kOrigin, kSpacing));
  const vismo::Image t =
      render_view(FieldView<float>(transposed.data(), kDims, kOrigin, kSpacing, FieldLayout{0, s}));
  EXPECT_IMAGES_BITWISE_EQUAL(a, t);
}

TEST(FieldViewRender, FlippedAxisWithNegativeStrideIsBitwiseIdentical) {
  // x stored backwards (stride -1): `data` points at node (0, 0, 0), the last element of its row.
  const Strides3 s{-1, kDims.x, kDims.x * kDims.y};
  const std::vector<float> flipped =
      make_storage<float>(0, static_cast<std::size_t>(kDims.x * kDims.y * kDims.z), kNaN,
                          [&](auto i, auto j, auto k) { return (kDims.x - 1 - i) + j * s.y + k * s.z; });
  const std::vector<float> plain = contiguous_floats();
  const vismo::Image a = render_view(FieldView<float>(plain.data(), kDims, kOrigin, kSpacing));
  const FieldView<float> view(flipped.data() + (kDims.x - 1), kDims, kOrigin, kSpacing, FieldLayout{0, s});
  ASSERT_EQ(view(0, 0, 0), plain[0]);
  EXPECT_IMAGES_BITWISE_EQUAL(a, render_view(view));
}

TEST(FieldViewRender, GhostLayersWithPaddedStridesAreBitwiseIdentical) {
  constexpr int kGhost = 1;
  const std::ptrdiff_t row = kDims.x + 2 * kGhost + 5, plane = row * (kDims.y + 2 * kGhost + 1);
  const Strides3 s{1, row, plane};
  const auto offset = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i + kGhost) + row * (j + kGhost) + plane * (k + kGhost);
  };
  const std::vector<double> data =
      make_storage<double>(kGhost, static_cast<std::size_t>(plane * (kDims.z + 2 * kGhost)), kNaN, offset);
  const std::vector<float> plain = contiguous_floats();
  const vismo::Image a = render_view(FieldView<float>(plain.data(), kDims, kOrigin, kSpacing));
  const vismo::Image b =
      render_view(FieldView<double>(data.data(), kDims, kOrigin, kSpacing, FieldLayout{kGhost, s}));
  EXPECT_IMAGES_BITWISE_EQUAL(a, b);
}

// --- bad input: InvalidArgument naming the field ---

template <class Fn>
void expect_invalid_naming(Fn&& make_view, const std::string& name, const std::string& what) {
  try {
    make_view();
    ADD_FAILURE() << "no exception; expected one about " << what;
  } catch (const vismo::InvalidArgument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'" + name + "'"), std::string::npos)
        << "message does not name the field: " << message;
    EXPECT_NE(message.find(what), std::string::npos) << "message does not say '" << what << "': " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST(FieldViewErrors, NullDataThrowsNamingTheField) {
  expect_invalid_naming([] { FieldView<float>(nullptr, kDims, kOrigin, kSpacing, {}, "density"); }, "density",
                        "null data");
  expect_invalid_naming([] { FieldView<double>(nullptr, kDims, kOrigin, kSpacing, {}, "pressure"); },
                        "pressure", "null data");
}

TEST(FieldViewErrors, FewerThanTwoNodesAlongAnyAxisThrows) {
  const float value = 1.0f;
  for (const Dims3 dims :
       {Dims3{1, 5, 5}, Dims3{5, 1, 5}, Dims3{5, 5, 1}, Dims3{0, 5, 5}, Dims3{5, -3, 5}, Dims3{1, 1, 1}}) {
    SCOPED_TRACE(std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z));
    expect_invalid_naming([&] { FieldView<float>(&value, dims, kOrigin, kSpacing, {}, "vorticity"); },
                          "vorticity", "at least 2 nodes");
  }
}

TEST(FieldViewErrors, ImplausiblyLargeDimsThrow) {
  const float value = 1.0f;
  const std::int64_t huge = (std::int64_t{1} << 30) + 1;
  for (const Dims3 dims :
       {Dims3{huge, 2, 2}, Dims3{2, huge, 2}, Dims3{2, 2, std::numeric_limits<std::int64_t>::max()}})
    expect_invalid_naming([&] { FieldView<float>(&value, dims, kOrigin, kSpacing, {}, "big"); }, "big",
                          "implausible dims");
}

TEST(FieldViewErrors, NonFiniteOrNonPositiveSpacingThrows) {
  const float value = 1.0f;
  for (const Vec3d spacing : {Vec3d{0, 1, 1}, Vec3d{1, -0.5, 1}, Vec3d{1, 1, kNaN}, Vec3d{kInf, 1, 1},
                              Vec3d{1, -kInf, 1}, Vec3d{1, 1, -0.0}}) {
    SCOPED_TRACE(std::to_string(spacing.x) + ", " + std::to_string(spacing.y) + ", " +
                 std::to_string(spacing.z));
    expect_invalid_naming([&] { FieldView<float>(&value, kDims, kOrigin, spacing, {}, "temperature"); },
                          "temperature", "spacing");
  }
}

TEST(FieldViewErrors, NonFiniteOriginThrows) {
  const double value = 1.0;
  for (const Vec3d origin : {Vec3d{kNaN, 0, 0}, Vec3d{0, kInf, 0}, Vec3d{0, 0, -kInf}}) {
    expect_invalid_naming([&] { FieldView<double>(&value, kDims, origin, kSpacing, {}, "velocity_x"); },
                          "velocity_x", "origin");
  }
}

TEST(FieldViewErrors, NegativeGhostLayersThrow) {
  const float value = 1.0f;
  expect_invalid_naming(
      [&] {
        FieldView<float>(&value, kDims, kOrigin, kSpacing, FieldLayout{-1, {}}, "rho");
      },
      "rho", "ghost");
}

TEST(FieldViewErrors, ZeroStrideThrows) {
  const float value = 1.0f;
  for (const Strides3 s :
       {Strides3{0, 21, 357}, Strides3{1, 0, 357}, Strides3{1, 21, 0}, Strides3{0, 0, 357}}) {
    SCOPED_TRACE(std::to_string(s.x) + ", " + std::to_string(s.y) + ", " + std::to_string(s.z));
    expect_invalid_naming(
        [&] {
          FieldView<float>(&value, kDims, kOrigin, kSpacing, FieldLayout{0, s}, "phi");
        },
        "phi", "zero stride");
  }
}

TEST(FieldViewErrors, BlockTooLargeForInt32OffsetsThrowsAtRenderNamingTheField) {
  // 2048^3 nodes need offsets beyond int32 (what SIMD gathers take). The view itself is fine (it never
  // reads), rendering must refuse before touching memory.
  const float value = 1.0f;
  const FieldView<float> view(&value, Dims3{2048, 2048, 2048}, kOrigin, kSpacing, {}, "huge_block");
  vismo::Scene scene = test_scene();
  expect_invalid_naming([&] { vismo::render_blocks({vismo::AnyField{view}}, scene); }, "huge_block", "int32");
}

TEST(FieldViewErrors, NonFiniteValueThrowsInDefaultSceneNamingTheNode) {
  // default_scene() scans the values for their range; a NaN must not become a NaN isosurface level.
  std::vector<float> data = contiguous_floats();
  data[contiguous_index(3, 2, 1, 0)] = std::numeric_limits<float>::quiet_NaN();
  const FieldView<float> view(data.data(), kDims, kOrigin, kSpacing, {}, "energy");
  expect_invalid_naming([&] { vismo::render(view); }, "energy", "(3, 2, 1)");
}

}  // namespace
