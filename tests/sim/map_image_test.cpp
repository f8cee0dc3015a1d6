#include "map_image.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <vector>

namespace sim = autodrone::sim;
namespace ap = autodrone::planner;

namespace {
std::vector<std::uint8_t> png(int w, int h, const std::vector<std::uint8_t>& grey) {
  std::vector<std::uint8_t> out;
  stbi_write_png_to_func([](void* ctx, void* data, int n) {
    auto* o = static_cast<std::vector<std::uint8_t>*>(ctx);
    o->insert(o->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + n);
  }, &out, w, h, 1, grey.data(), w);
  return out;
}
}  // namespace

TEST(MapImage, DarkPixelsAreObstaclesTopRowFirst) {
  // 3 x 2: top row dark, light, dark; bottom row all light.
  const ap::Grid g = sim::grid_from_image(png(3, 2, {0, 255, 10, 200, 255, 255}), "img.png", 2.0, 0.5, 30);
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.cell_size(), 2.0);
  EXPECT_TRUE(g.blocked(0, 1));
  EXPECT_FALSE(g.blocked(1, 1));
  EXPECT_TRUE(g.blocked(2, 1));
  EXPECT_FALSE(g.blocked(0, 0));
  EXPECT_DOUBLE_EQ(g.obstacle_height(0, 1), 30);
  EXPECT_EQ(g.blocked_count(), 2u);
}

TEST(MapImage, AChunkLongerThanTheFileIsRefusedBeforeStbSeesIt) {
  // Found by fuzz-png_map: a chunk claiming 2 GB made stb_image allocate it.
  std::vector<std::uint8_t> p = png(2, 2, {0, 0, 0, 0});
  const std::size_t idat = 33;  // signature 8 + IHDR 25: the IDAT chunk's length field
  ASSERT_EQ(std::string(p.begin() + idat + 4, p.begin() + idat + 8), "IDAT");
  p[idat] = 0x7f;
  try {
    sim::grid_from_image(p, "bomb.png", 1, 0.5, 1e9);
    FAIL() << "a chunk past the end was read";
  } catch (const ap::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.png: the PNG's IDAT chunk at byte 33 claims"), std::string::npos) << e.what();
  }
  p.resize(40);
  EXPECT_THROW(sim::grid_from_image(p, "cut.png", 1, 0.5, 1e9), ap::MapError);
}

TEST(MapImage, WhatItCannotReadIsRefusedBeforeAnythingIsAllocated) {
  const std::vector<std::uint8_t> junk{'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'};
  try {
    sim::grid_from_image(junk, "junk.png", 1, 0.5, 1e9);
    FAIL() << "junk was read";
  } catch (const ap::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.png: not a PNG file"), std::string::npos) << e.what();
  }
  // A real PNG whose header claims 10 000 x 10 000 pixels: refused by its size, before decoding.
  std::vector<std::uint8_t> big = png(1, 1, {0});
  const std::uint32_t side = 10000;
  for (int k = 0; k < 4; ++k) big[16 + k] = big[20 + k] = static_cast<std::uint8_t>(side >> (24 - 8 * k));
  try {
    sim::grid_from_image(big, "big.png", 1, 0.5, 1e9);
    FAIL() << "a 10000 x 10000 image was read";
  } catch (const ap::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("big.png: the image is 10000 x 10000 pixels"), std::string::npos) << e.what();
  }
}
