#include "autodrone/draw/canvas.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <filesystem>

namespace ad = autodrone::draw;

namespace {
ad::Rgb pixel(const std::vector<std::uint8_t>& px, int w, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3;
  return {px[i], px[i + 1], px[i + 2]};
}
const ad::Rgb kWhite{255, 255, 255}, kRed{255, 0, 0}, kBlue{0, 0, 255};
}  // namespace

TEST(Canvas, ColoursParseAndPrint) {
  EXPECT_EQ(ad::rgb("#1f77b4"), (ad::Rgb{0x1f, 0x77, 0xb4}));
  EXPECT_EQ(ad::rgb("ff0000"), kRed);
  EXPECT_EQ(ad::rgb("#12345"), (ad::Rgb{}));  // not six digits
  EXPECT_EQ(ad::hex({0x1f, 0x77, 0xb4}), "#1f77b4");
  EXPECT_EQ(ad::palette(0), ad::palette(10));
  EXPECT_THROW(ad::Canvas(0, 10), std::invalid_argument);
}

TEST(Canvas, ARectCoversItsPixelsAndHalfAPixelAtAHalfEdge) {
  ad::Canvas c(10, 10);
  c.rect(2, 2, 3.5, 3, kRed);
  const auto px = c.raster();
  EXPECT_EQ(pixel(px, 10, 3, 3), kRed);
  EXPECT_EQ(pixel(px, 10, 1, 3), kWhite);
  EXPECT_EQ(pixel(px, 10, 3, 5), kWhite);  // rows 2..4 only
  const ad::Rgb half = pixel(px, 10, 5, 3);  // x 5..5.5 is half covered
  EXPECT_EQ(half.r, 255);
  EXPECT_NEAR(half.g, 128, 1);
  // Crisp rectangles that tile a row of pixels cover it whole, with no seam.
  ad::Canvas t(10, 4);
  t.rect(0, 0.5, 10, 1.25, kBlue, 1, true);
  t.rect(0, 1.75, 10, 1.25, kBlue, 1, true);
  const auto tp = t.raster();
  EXPECT_EQ(pixel(tp, 10, 4, 1), kBlue);
  EXPECT_EQ(pixel(tp, 10, 4, 2), kBlue);
  EXPECT_NE(t.svg().find("crispEdges"), std::string::npos);
}

TEST(Canvas, OpacityBlendsOverWhatIsBelow) {
  ad::Canvas c(4, 4);
  c.rect(0, 0, 4, 4, kBlue);
  c.rect(0, 0, 4, 4, kRed, 0.5);
  const ad::Rgb p = pixel(c.raster(), 4, 1, 1);
  EXPECT_NEAR(p.r, 128, 1);
  EXPECT_EQ(p.g, 0);
  EXPECT_NEAR(p.b, 128, 1);
}

TEST(Canvas, ALineCoversItsWidthAndNothingFarFromIt) {
  ad::Canvas c(40, 40);
  c.line({5, 5}, {35, 35}, {kRed, 3});
  const auto px = c.raster();
  EXPECT_EQ(pixel(px, 40, 20, 20), kRed);      // on the diagonal
  EXPECT_EQ(pixel(px, 40, 30, 10), kWhite);    // far off it
  EXPECT_EQ(pixel(px, 40, 38, 38), kWhite);    // beyond its end cap
  // A dashed line leaves gaps along its length.
  ad::Canvas d(40, 4);
  d.line({0, 2}, {40, 2}, {kRed, 2, 1, 4, 4});
  const auto dp = d.raster();
  int red = 0;
  for (int x = 0; x < 40; ++x) red += pixel(dp, 40, x, 2).g < 128;
  EXPECT_GT(red, 12);
  EXPECT_LT(red, 30);
}

TEST(Canvas, ACircleAndItsOutline) {
  ad::Canvas c(30, 30);
  c.circle({15, 15}, 8, kBlue, 1, {kRed, 2});
  const auto px = c.raster();
  EXPECT_EQ(pixel(px, 30, 15, 15), kBlue);
  EXPECT_EQ(pixel(px, 30, 15, 7), kRed);  // on the ring (y 15 - 8)
  EXPECT_EQ(pixel(px, 30, 2, 2), kWhite);
}

TEST(Canvas, TextInkLiesBesideItsAnchorAsAnchored) {
  auto ink_columns = [](ad::Anchor a) {
    ad::Canvas c(200, 30);
    c.text({100, 20}, "Delivered 30", 12, {0, 0, 0}, a);
    const auto px = c.raster();
    int lo = 200, hi = -1;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 200; ++x)
        if (pixel(px, 200, x, y).r < 128) lo = std::min(lo, x), hi = std::max(hi, x);
    return std::pair{lo, hi};
  };
  const auto [s0, s1] = ink_columns(ad::Anchor::start);
  const auto [e0, e1] = ink_columns(ad::Anchor::end);
  const auto [m0, m1] = ink_columns(ad::Anchor::middle);
  EXPECT_GE(s0, 99);
  EXPECT_GT(s1, 150);
  EXPECT_LE(e1, 101);
  EXPECT_LT(m0, 100);
  EXPECT_GT(m1, 100);
  // The SVG escapes what XML must not see raw.
  ad::Canvas c(10, 10);
  c.text({0, 5}, "a < b & c", 10, {0, 0, 0});
  EXPECT_NE(c.svg().find("a &lt; b &amp; c"), std::string::npos);
}

TEST(Canvas, AnImageIsScaledIntoItsRectangleAndEmbeddedInTheSvg) {
  ad::Canvas c(20, 10);
  // 2 x 1 image: red then blue.
  c.image(0, 0, 20, 10, 2, 1, {255, 0, 0, 0, 0, 255});
  const auto px = c.raster();
  EXPECT_EQ(pixel(px, 20, 4, 5), kRed);
  EXPECT_EQ(pixel(px, 20, 15, 5), kBlue);
  EXPECT_NE(c.svg().find("data:image/png;base64,"), std::string::npos);
  EXPECT_THROW(c.image(0, 0, 1, 1, 2, 2, {1, 2, 3}), std::invalid_argument);
}

TEST(Canvas, ThePngReadsBackAsTheRaster) {
  ad::Canvas c(16, 8);
  c.rect(0, 0, 8, 8, kRed);
  c.circle({12, 4}, 3, kBlue);
  const auto path = (std::filesystem::temp_directory_path() / "autodrone_canvas_test.png").string();
  std::string error;
  ASSERT_TRUE(c.write_png(path, &error)) << error;
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
  ASSERT_NE(data, nullptr);
  const auto px = c.raster();
  EXPECT_EQ(w, 16);
  EXPECT_EQ(h, 8);
  EXPECT_TRUE(std::equal(px.begin(), px.end(), data));
  stbi_image_free(data);
  std::filesystem::remove(path);
  EXPECT_FALSE(c.write_png("/nonexistent-dir/x.png", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.png"), std::string::npos);
}
