#include "autodrone/draw/plot.hpp"

#include <gtest/gtest.h>

namespace ad = autodrone::draw;

TEST(Plot, LinearTicksAreRoundAndSpanTheRange) {
  const auto t = ad::ticks(0.3, 9.2, false, 5);
  ASSERT_GE(t.size(), 4u);
  EXPECT_LE(t.front(), 0.3);
  EXPECT_GE(t.back(), 9.2);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);
  EXPECT_EQ(ad::ticks(-1, 1, false, 4), (std::vector<double>{-1, -0.5, 0, 0.5, 1}));
}

TEST(Plot, LogTicksArePowersOfTen) {
  EXPECT_EQ(ad::ticks(-1, 2, true), (std::vector<double>{0.1, 1, 10, 100}));
  EXPECT_EQ(ad::ticks(0, 10, true, 5).size(), 6u);  // thinned to every second power
}

TEST(Plot, TickLabelsAreShort) {
  EXPECT_EQ(ad::tick_label(0.5), "0.5");
  EXPECT_EQ(ad::tick_label(20), "20");
  EXPECT_EQ(ad::tick_label(15000), "15k");
  EXPECT_EQ(ad::tick_label(2e6), "2M");
}

TEST(Plot, AChartDrawsItsSeriesLegendAndSpreadInsideItsRectangle) {
  ad::Canvas c(400, 300);
  ad::ChartDef def;
  def.title = "delivered";
  def.x_label = "drones";
  def.y_label = "orders";
  def.series.push_back({"fewest cells", ad::palette(0), {{10, 5}, {50, 20}, {100, 30}}, {{4, 6}, {18, 22}, {29, 31}}});
  def.references.push_back({32, "ordered", {214, 39, 40}});
  ad::draw_chart(c, def, 0, 0, 400, 300);
  const std::string svg = c.svg();
  EXPECT_NE(svg.find(">fewest cells<"), std::string::npos);
  EXPECT_NE(svg.find(">ordered<"), std::string::npos);
  EXPECT_NE(svg.find(">drones<"), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90"), std::string::npos);  // the y label stands
  // Every drawn pixel of the series' colour lies within the chart's rectangle,
  // and the line reaches from the left to the right part of the plot area.
  const auto px = c.raster();
  int lo = 400, hi = -1;
  const ad::Rgb blue = ad::palette(0);
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 400; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * 400 + static_cast<std::size_t>(x)) * 3;
      if (ad::Rgb{px[i], px[i + 1], px[i + 2]} == blue) lo = std::min(lo, x), hi = std::max(hi, x);
    }
  EXPECT_LT(lo, 80);
  EXPECT_GT(hi, 370);
}

TEST(Plot, BarsAndAnEmptyChart) {
  ad::Canvas c(300, 200);
  ad::ChartDef def;
  def.bars = {{"1000", "loss 0 %", 5e4}, {"10000", "", 2e5}};
  def.references = {{3e5, "ceiling"}};
  ad::draw_chart(c, def, 0, 0, 300, 200);
  EXPECT_NE(c.svg().find(">loss 0 %<"), std::string::npos);
  ad::Canvas e(300, 200);
  ad::draw_chart(e, {}, 0, 0, 300, 200);
  EXPECT_NE(e.svg().find(">no data<"), std::string::npos);
}

TEST(Plot, ACategoricalAxisLabelsItsTicksAndPlacesPointsByIndex) {
  ad::Canvas c(400, 300);
  ad::ChartDef def;
  def.x_categories = {"fewest_cells", "shortest"};
  def.series.push_back({"", ad::palette(1), {{0, 5}, {1, 7}}, {}});
  ad::draw_chart(c, def, 0, 0, 400, 300);
  const std::string svg = c.svg();
  EXPECT_NE(svg.find(">fewest_cells<"), std::string::npos);
  EXPECT_NE(svg.find(">shortest<"), std::string::npos);
  // Indices 0 and 1 sit a half slot in from the ends: neither point is on the frame.
  const auto px = c.raster();
  int lo = 400, hi = -1;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 400; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * 400 + static_cast<std::size_t>(x)) * 3;
      if (ad::Rgb{px[i], px[i + 1], px[i + 2]} == ad::palette(1)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
  EXPECT_GT(lo, 100);
  EXPECT_LT(hi, 320);
}
