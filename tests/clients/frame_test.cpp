#include "frame.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace av = autodrone::view;

TEST(Frame, EncodesTheDocumentedLayoutAndDecodesBack) {
  av::FrameStatus st;
  st.sim_time = 1234.5;
  st.real_time_factor = 19.5f;
  st.speed = 20;
  st.paused = true;
  st.orders = 9, st.pending = 3, st.delivered = 6, st.rejected = 1, st.collisions = 2, st.separation_losses = 4;
  std::vector<av::FrameDrone> drones{{7, 10.5f, 20.25f, 30, 90, 11.8f, 4, 200, 3, 1}, {8, -1, -2, 0, 0, 0, 0, 255, 0, 0}};
  std::vector<av::FrameObstacle> movers{{5, 6, 2, 3, 40}};
  const std::string bytes = av::encode_frame(42, st, drones, movers);
  ASSERT_EQ(bytes.size(), av::kFrameHeaderBytes + 2 * av::kFrameDroneBytes + av::kFrameObstacleBytes);
  // The page reads these offsets (view.js): magic, drone count at 28, first drone's x at 68, its phase at 88.
  EXPECT_EQ(bytes.substr(0, 4), "ADV1");
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 28, 4);
  EXPECT_EQ(n, 2u);
  float x = 0;
  std::memcpy(&x, bytes.data() + 68, 4);
  EXPECT_FLOAT_EQ(x, 10.5f);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[88]), 4);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[24]), 1);  // paused

  std::uint32_t seq = 0;
  av::FrameStatus back;
  std::vector<av::FrameDrone> d;
  std::vector<av::FrameObstacle> o;
  ASSERT_TRUE(av::decode_frame(bytes, seq, back, d, o));
  EXPECT_EQ(seq, 42u);
  EXPECT_DOUBLE_EQ(back.sim_time, 1234.5);
  EXPECT_TRUE(back.paused);
  EXPECT_FALSE(back.finished);
  EXPECT_EQ(back.separation_losses, 4u);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].id, 7);
  EXPECT_FLOAT_EQ(d[0].speed, 11.8f);
  EXPECT_EQ(d[0].battery, 200);
  EXPECT_EQ(d[0].flags, 3);
  EXPECT_EQ(d[1].battery, 255);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_FLOAT_EQ(o[0].height, 40);
  // Not a frame: too short, a wrong magic, a size that does not match the counts.
  EXPECT_FALSE(av::decode_frame(bytes.substr(0, 10), seq, back, d, o));
  EXPECT_FALSE(av::decode_frame("XXXX" + bytes.substr(4), seq, back, d, o));
  EXPECT_FALSE(av::decode_frame(bytes + "x", seq, back, d, o));
}

TEST(Frame, TenThousandDronesFitInUnderThreeHundredKilobytes) {
  const std::vector<av::FrameDrone> drones(10000);
  EXPECT_EQ(av::encode_frame(0, {}, drones, {}).size(), 64u + 28u * 10000u);
}
