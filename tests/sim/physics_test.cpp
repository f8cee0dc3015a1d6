// Room: physics. Layers filter what collides; contacts are reported once as
// they begin; a disabled body does not move.
#include "physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace autodrone::sim {
namespace {

TEST(Physics, LayerBitsByHeight) {
  const std::vector<double> layers{30, 60, 90};
  EXPECT_EQ(layer_bits(layers, 20), 0);
  EXPECT_EQ(layer_bits(layers, 45), 0b001);
  EXPECT_EQ(layer_bits(layers, 60), 0b001);  // a roof at the layer's altitude does not block it
  EXPECT_EQ(layer_bits(layers, 100), 0b111);
}

TEST(Physics, DronesOnOneLayerCollideOnOthersNot) {
  for (int other_layer : {0, 1}) {
    Physics ph(false);
    const int a = ph.add_drone({0, 0}, 0.5, 2), b = ph.add_drone({4, 0}, 0.5, 2);
    ph.set_drone_layer(a, 0);
    ph.set_drone_layer(b, other_layer);
    ph.set_drone_enabled(a, true);
    ph.set_drone_enabled(b, true);
    ph.set_drone_velocity(a, {5, 0});
    ph.set_drone_velocity(b, {-5, 0});
    std::vector<Contact> all;
    for (int i = 0; i < 50; ++i) {
      ph.step(0.02);
      for (const Contact& c : ph.take_contacts()) all.push_back(c);
    }
    if (other_layer == 0) {
      ASSERT_EQ(all.size(), 1u);  // once, as it began
      EXPECT_EQ(std::min(all[0].drone, all[0].other_drone), 0);
      EXPECT_EQ(std::max(all[0].drone, all[0].other_drone), 1);
    } else {
      EXPECT_TRUE(all.empty());
    }
  }
}

TEST(Physics, StaticBoxHitsOnlyTheLayersItReaches) {
  for (std::uint16_t bits : {std::uint16_t{0b01}, std::uint16_t{0b10}}) {
    Physics ph(false);
    const StaticBox box{10, 0, 11, 3, 1.0, bits};  // x 10..12 m, y 0..4 m
    ph.set_statics(std::span(&box, 1));
    const int d = ph.add_drone({5, 2}, 0.5, 2);
    ph.set_drone_layer(d, 0);
    ph.set_drone_enabled(d, true);
    ph.set_drone_velocity(d, {10, 0});
    std::vector<Contact> all;
    for (int i = 0; i < 60; ++i) {
      ph.step(0.02);
      for (const Contact& c : ph.take_contacts()) all.push_back(c);
    }
    if (bits & 1) {
      ASSERT_EQ(all.size(), 1u);
      EXPECT_EQ(all[0].other_drone, -1);
    } else {
      EXPECT_TRUE(all.empty());  // the box is below layer 0
    }
  }
}

// Every box is hit, each on its own layers, and replacing them replaces all:
// the boxes share one static body (Box2D walks its bodies at every step).
TEST(Physics, EveryStaticBoxIsHitAndReplacedTogether) {
  Physics ph(false);
  const std::vector<StaticBox> boxes{{10, 0, 11, 3, 1.0, 0b01}, {10, 10, 11, 13, 1.0, 0b10}, {10, 20, 11, 23, 1.0, 0b01}};
  ph.set_statics(boxes);
  std::vector<int> ids;
  for (double y : {2.0, 12.0, 22.0}) {
    const int d = ph.add_drone({5, y}, 0.5, 2);
    ph.set_drone_layer(d, 0);
    ph.set_drone_enabled(d, true);
    ph.set_drone_velocity(d, {10, 0});
    ids.push_back(d);
  }
  std::vector<Contact> all;
  for (int i = 0; i < 60; ++i) {
    ph.step(0.02);
    for (const Contact& c : ph.take_contacts()) all.push_back(c);
  }
  std::vector<int> hit;
  for (const Contact& c : all) {
    EXPECT_EQ(c.other_drone, -1);
    hit.push_back(c.drone);
  }
  std::sort(hit.begin(), hit.end());
  EXPECT_EQ(hit, (std::vector<int>{ids[0], ids[2]}));  // the middle box stands below layer 0
  // Replaced by nothing: the drones fly back through where the boxes were.
  ph.set_statics({});
  for (int d : ids) {
    ph.place_drone(d, {5, ph.drone_position(d).y});
    ph.set_drone_velocity(d, {10, 0});
  }
  for (int i = 0; i < 60; ++i) {
    ph.step(0.02);
    EXPECT_TRUE(ph.take_contacts().empty());
  }
}

TEST(Physics, DisabledBodiesStayPut) {
  Physics ph(false);
  const int d = ph.add_drone({1, 1}, 0.5, 2);
  EXPECT_FALSE(ph.drone_enabled(d));
  ph.set_drone_velocity(d, {3, 0});
  ph.step(0.1);
  EXPECT_FLOAT_EQ(ph.drone_position(d).x, 1.0f);
  ph.set_drone_enabled(d, true);
  ph.set_drone_velocity(d, {3, 0});
  ph.step(0.1);
  EXPECT_NEAR(ph.drone_position(d).x, 1.3f, 1e-5);
  ph.stop_drone(d);
  EXPECT_FLOAT_EQ(ph.drone_velocity(d).x, 0.0f);
  ph.place_drone(d, {7, 8});
  EXPECT_FLOAT_EQ(ph.drone_position(d).y, 8.0f);
}

}  // namespace
}  // namespace autodrone::sim
