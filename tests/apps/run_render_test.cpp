#include "run_render.hpp"

#include "autodrone/planner/planner.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace ar = autodrone::render;
namespace ad = autodrone::draw;
namespace sim = autodrone::sim;
namespace ap = autodrone::planner;

namespace {

// A tall wall between the base (left) and the drop point (right), with a gap at the top.
const char* kWall = R"(
name: wall
seed: 3
world: {width: 100, height: 60, cell: 2}
map:
  polygons:
    - {points: [[48, 0], [52, 0], [52, 44], [48, 44]], height: 200}
bases:
  - {name: home, position: [20, 20], drones: 1}
perception: {radius: 80, time: 1}
layers: [30]
orders:
  - {id: o1, release: 0, to: [80, 20], payload: 0.5}
)";

sim::ScenarioDef wall() { return sim::parse_scenario(kWall, "<wall>", "."); }

// Every piece of every track is free in the map (the wall is taller than any layer).
void expect_tracks_avoid_the_map(const ad::RunPicture& p, const ap::Grid& map) {
  for (const ad::Track& t : p.tracks)
    for (std::size_t i = 1; i < t.points.size(); ++i) {
      const ap::Vec2 seg[2] = {{t.points[i - 1].x, t.points[i - 1].y}, {t.points[i].x, t.points[i].y}};
      std::string why;
      EXPECT_TRUE(ap::path_is_free(map, seg, true, &why)) << "drone " << t.drone << ": " << why;
    }
}

int returning_points(const ad::Track& t) {
  int n = 0;
  for (const ad::TrackPoint& q : t.points) n += q.returning;
  return n;
}

}  // namespace

TEST(RunRender, TheMapLayerKeepsHeightsAndMarksWalls) {
  ap::Grid g(3, 2, 2.0);
  g.set(0, 0, true, 20);
  g.set(2, 1, true);  // no height given: a wall
  const ad::MapLayer m = ar::map_layer(g);
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 2);
  EXPECT_DOUBLE_EQ(m.cell_m, 2.0);
  EXPECT_FLOAT_EQ(m.heights[0], 20.f);
  EXPECT_FLOAT_EQ(m.heights[1], 0.f);
  EXPECT_GE(m.heights[5], 1e8f);
}

TEST(RunRender, TheTracerDrawsTheFlownLegsRoundTheWallAndTheDelivery) {
  const sim::ScenarioDef def = wall();
  sim::World w(def);
  ar::RunTracer tracer(w);
  for (int i = 0; i < 200000 && !w.finished(); ++i) {
    w.step();
    tracer.add(w, w.step_events());
  }
  ASSERT_TRUE(w.finished());
  ASSERT_EQ(w.metrics().delivered, 1);
  const ad::RunPicture p = tracer.picture(w, "figures");
  ASSERT_EQ(p.tracks.size(), 1u);
  EXPECT_GT(p.tracks[0].points.size(), 4u);
  expect_tracks_avoid_the_map(p, def.map);
  // Over the wall's top end (y > 44) on the way out and back.
  double top = 0;
  for (const ad::TrackPoint& q : p.tracks[0].points) top = std::max(top, q.y);
  EXPECT_GT(top, 44.0);
  EXPECT_GT(returning_points(p.tracks[0]), 0);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::delivery), 1);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::base), 1);
  EXPECT_EQ(p.title, "wall");
  EXPECT_EQ(p.figures, "figures");
  const ad::Canvas c = ad::draw_run(p);
  EXPECT_NE(c.svg().find(">delivered (1)<"), std::string::npos);
}

TEST(RunRender, AnEventLogIsRedrawnRoundTheMapWhereItsChordsWouldCrossIt) {
  // Two events either side of the wall at cruise altitude: the straight piece
  // would cross it, so the picture goes round its top.
  std::istringstream log(
      R"({"t":1.0,"type":"order_assigned","drone":0,"x":20.0,"y":20.0,"z":30.0,"order":"o1"})" "\n"
      R"({"t":9.0,"type":"delivered","drone":0,"x":80.0,"y":20.0,"z":0.0,"order":"o1"})" "\n\n"
      R"({"t":20.0,"type":"returned","drone":0,"x":20.0,"y":20.0,"z":0.0})" "\n"
      R"({"t":21.0,"type":"collision","drone":0,"x":20.0,"y":20.0,"z":0.0,"detail":"x"})" "\n"
      R"({"t":22.0,"type":"separation_lost","drone":0,"x":20.0,"y":20.0,"z":0.0})" "\n"
      R"({"t":23.0,"type":"order_rejected","drone":-1,"x":70.0,"y":50.0,"z":0.0,"order":"o2"})" "\n");
  const sim::ScenarioDef def = wall();
  const ad::RunPicture p = ar::picture_from_events(def, log, "log.jsonl");
  ASSERT_EQ(p.tracks.size(), 1u);
  EXPECT_GT(p.tracks[0].points.size(), 3u);  // deflection points added
  expect_tracks_avoid_the_map(p, def.map);
  EXPECT_GT(returning_points(p.tracks[0]), 0);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::delivery), 1);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::collision), 1);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::separation_loss), 1);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::rejection), 1);
  const std::string svg = ad::draw_run(p).svg();
  EXPECT_NE(svg.find(">collision (1)<"), std::string::npos);
  EXPECT_NE(svg.find(">separation lost (1)<"), std::string::npos);

  std::istringstream bad(R"({"t":1.0,"type":"delivered","drone":0,"x":1.0,"y":2.0})" "\n" R"({"t":2.0,"type":"delivered"})" "\n");
  try {
    ar::picture_from_events(def, bad, "log.jsonl");
    FAIL() << "a line with no drone was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("log.jsonl:2: an event needs \"drone\""), std::string::npos) << e.what();
  }
  std::istringstream junk("{not json\n");
  EXPECT_THROW(ar::picture_from_events(def, junk, "log.jsonl"), std::runtime_error);
}

TEST(RunRender, ARecordingGivesTheMapTracksMarksAndMovers) {
  std::istringstream rec(
      R"({"autodrone_recording":1,"domain":0})" "\n"
      R"({"t":0.1,"topic":"autodrone/world","sample":{"scenario":"rec","width":4,"height":2,"cell_size_m":5.0,"blocked":[{"start":5,"length":2,"height_m":40.0}],"bases":[{"name":"home","position":{"x":2.0,"y":2.0}}]}})" "\n"
      R"({"t":0.2,"topic":"autodrone/drone_state","sample":{"id":3,"x":2.0,"y":2.0,"z":0.0,"returning":false}})" "\n"
      R"({"t":0.3,"topic":"autodrone/drone_state","sample":{"id":3,"x":18.0,"y":2.0,"z":30.0,"returning":false}})" "\n"
      R"({"t":0.4,"topic":"autodrone/drone_state","sample":{"id":3,"x":10.0,"y":3.0,"z":30.0,"returning":true}})" "\n"
      R"({"t":0.4,"topic":"autodrone/event","sample":{"type":"delivered","drone":3,"where":{"x":18.0,"y":2.0},"z":0.0}})" "\n"
      R"({"t":0.5,"topic":"autodrone/obstacle_state","sample":{"id":0,"position":{"x":5.0,"y":5.0},"width_m":2.0,"depth_m":3.0}})" "\n"
      R"({"t":0.6,"topic":"rt/clock","sample":{}})" "\n");
  const ad::RunPicture p = ar::picture_from_recording(rec, "rec.jsonl");
  EXPECT_EQ(p.title, "rec");
  ASSERT_EQ(p.map.heights.size(), 8u);
  EXPECT_FLOAT_EQ(p.map.heights[4], 0.f);
  EXPECT_FLOAT_EQ(p.map.heights[5], 40.f);
  EXPECT_FLOAT_EQ(p.map.heights[6], 40.f);
  ASSERT_EQ(p.tracks.size(), 1u);
  EXPECT_EQ(p.tracks[0].drone, 3);
  EXPECT_EQ(p.tracks[0].points.size(), 3u);
  EXPECT_TRUE(p.tracks[0].points[2].returning);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::delivery), 1);
  EXPECT_EQ(ad::count_marks(p, ad::MarkKind::base), 1);
  ASSERT_EQ(p.movers.size(), 1u);
  EXPECT_DOUBLE_EQ(p.movers[0].depth, 3.0);

  std::istringstream none(R"({"t":0.2,"topic":"autodrone/drone_state","sample":{"id":3,"x":2.0,"y":2.0,"z":0.0,"returning":false}})" "\n");
  EXPECT_THROW(ar::picture_from_recording(none, "rec.jsonl"), std::runtime_error);
  std::istringstream outside(
      R"({"t":0.1,"topic":"autodrone/world","sample":{"scenario":"r","width":2,"height":2,"cell_size_m":1.0,"blocked":[{"start":3,"length":5,"height_m":1.0}],"bases":[]}})" "\n");
  try {
    ar::picture_from_recording(outside, "rec.jsonl");
    FAIL() << "a run past the map was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rec.jsonl:1: a blocked run lies outside the map"), std::string::npos) << e.what();
  }
}

TEST(RunRender, TheFiguresLineSaysWhatWasDelivered) {
  const nlohmann::json report = {{"delivered", 28}, {"orders", 30}, {"rejected", 2}, {"collisions", 0}, {"separation_losses", 1},
                                 {"failures", 0}, {"sim_time_s", 1016.8},
                                 {"per_order", {{{"delivered", true}, {"energy_wh", 10.0}}, {{"delivered", true}, {"energy_wh", 20.0}}, {{"delivered", false}}}}};
  EXPECT_EQ(ar::figures_line(report),
            "delivered 28 of 30, rejected 2, collisions 0, separation losses 1, failures 0; 1017 s simulated, 15.0 Wh a delivered order");
}
