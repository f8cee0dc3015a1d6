#include "autodrone/sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace sw = autodrone::sweep;
namespace fs = std::filesystem;

namespace {

// A tiny base scenario in a fresh folder, with a MovingAI map beside it.
struct Fixture {
  fs::path dir = fs::path(testing::TempDir()) / ("sweep-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
  Fixture() {
    fs::remove_all(dir);
    fs::create_directories(dir / "maps");
    std::ofstream(dir / "maps" / "tiny.map") << "type octile\nheight 8\nwidth 8\nmap\n........\n........\n...@@...\n...@@...\n........\n........\n........\n........\n";
    std::ofstream(dir / "base.yaml") << "name: tiny\nseed: 5\nworld: {cell: 5}\nmap: {movingai: maps/tiny.map}\n"
                                        "bases:\n  - {name: b, position: [2, 2], drones: 2}\nlayers: [30]\n"
                                        "orders:\n  - {id: o1, to: [35, 35]}\n";
  }
  sw::SweepDef parse(const std::string& text) const { return sw::parse_sweep(text, "study.yaml", dir); }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sw::SweepError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Sweep, ParsesBaseVarySeedsAndMetrics) {
  Fixture fx;
  const sw::SweepDef s = fx.parse("base: base.yaml\nvary:\n  bases[0].drones: [1, 2]\n  layers: [[30], [30, 60]]\nseeds: [3, 4]\nmetrics: [delivered, planner.us_p99]\n");
  EXPECT_EQ(s.base, fx.dir / "base.yaml");
  ASSERT_EQ(s.vary.size(), 2u);
  EXPECT_EQ(s.vary[0].path, "bases[0].drones");
  EXPECT_EQ(s.vary[0].values, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(s.vary[1].values, (std::vector<std::string>{"[30]", "[30, 60]"}));
  EXPECT_EQ(s.vary[1].line, 4);
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(s.metrics, (std::vector<std::string>{"delivered", "planner.us_p99"}));
  EXPECT_EQ(fx.parse("base: base.yaml\n").metrics.size(), 4u);  // the defaults
}

TEST(Sweep, BadFilesNameLineColumnAndField) {
  Fixture fx;
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvray: {}\n"); }), "study.yaml:2:1: vray: unknown field (expected one of: base, vary, seeds, metrics)");
  EXPECT_EQ(error_of([&] { fx.parse("vary: {}\n"); }), "study.yaml:1:1: base: needs the base scenario's file, relative to the sweep file");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvary:\n  bases[0.drones: [1]\n"); }),
            "study.yaml:3:3: vary.bases[0.drones: not a key path (expected names joined by '.', with [N] for a list entry, e.g. bases[0].drones)");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvary:\n  layers: []\n"); }), "study.yaml:3:11: vary.layers: expected a non-empty list of values");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvary:\n  layers: [[30], [30]]\n"); }), "study.yaml:3:18: vary.layers: the value [30] is given twice");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvary:\n  seed: [1, 2]\n"); }), "study.yaml:3:3: vary.seed: the seed is varied by seeds:, not in vary:");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nseeds: [1, x]\n"); }), "study.yaml:2:12: seeds[1]: expected a whole number");
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nseeds: [1, 1]\n"); }), "study.yaml:2:12: seeds[1]: the seed 1 is given twice");
  EXPECT_NE(error_of([&] { fx.parse("base: base.yaml\nmetrics: [delivred]\n"); }).find("study.yaml:2:11: metrics[0]: unknown metric 'delivred' (expected one of: orders, delivered"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { fx.parse("base: base.yaml\nvary: [1\n"); }).substr(0, 11), "study.yaml:");
}

TEST(Sweep, RunsAreTheProductWithTheLastParameterFastestAndSeedsInnermost) {
  Fixture fx;
  const sw::SweepDef s = fx.parse("base: base.yaml\nvary:\n  bases[0].drones: [1, 2]\n  layers: [[30], [30, 60]]\nseeds: [3, 4]\n");
  fs::create_directories(fx.dir / "out" / "runs");
  const auto runs = sw::make_runs(s, fx.dir / "out" / "runs");
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].name, "bases0.drones=1_layers=30_seed=3");
  EXPECT_EQ(runs[1].name, "bases0.drones=1_layers=30_seed=4");
  EXPECT_EQ(runs[2].name, "bases0.drones=1_layers=30-60_seed=3");
  EXPECT_EQ(runs[7].name, "bases0.drones=2_layers=30-60_seed=4");
  EXPECT_EQ(runs[7].values, (std::vector<std::string>{"2", "[30, 60]"}));
  // The run's file sets its values and seed, and finds the base's map from where it will be written.
  const std::string& text = runs[7].scenario;
  EXPECT_NE(text.find("seed: 4"), std::string::npos);
  EXPECT_NE(text.find("drones: 2"), std::string::npos);
  EXPECT_NE(text.find("movingai: ../../maps/tiny.map"), std::string::npos) << text;
  EXPECT_NE(text.find("name: bases0.drones=2_layers=30-60_seed=4"), std::string::npos);
}

TEST(Sweep, WithoutSeedsTheBaseSeedRunsOnceAndMissingMappingsAreMade) {
  Fixture fx;
  const auto runs = sw::make_runs(fx.parse("base: base.yaml\nvary:\n  drone.cruise_speed: [8]\n"), fx.dir);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].seed, 5u);
  EXPECT_NE(runs[0].scenario.find("cruise_speed: 8"), std::string::npos);
}

TEST(Sweep, AValueThatMakesABadScenarioIsReportedWithItsLine) {
  Fixture fx;
  EXPECT_EQ(error_of([&] { sw::make_runs(fx.parse("base: base.yaml\nvary:\n  bases[3].drones: [1]\n"), fx.dir); }),
            "study.yaml:3:3: vary.bases[3].drones: bases[3]: the base scenario's bases has 1 entries");
  const std::string e = error_of([&] { sw::make_runs(fx.parse("base: base.yaml\nvary:\n  layer_choice: [shortest, tallest]\n"), fx.dir); });
  EXPECT_EQ(e.rfind("study.yaml:3:3: vary.layer_choice: the value tallest makes a bad scenario: ", 0), 0u) << e;
  EXPECT_NE(e.find("layer_choice"), std::string::npos);
  EXPECT_EQ(error_of([&] { sw::make_runs(fx.parse("base: missing.yaml\n"), fx.dir); }).find("missing.yaml: cannot open") != std::string::npos, true);
}

TEST(Sweep, RunNamesAreSafeAndBounded) {
  std::vector<sw::Parameter> vary{{"map.polygons[0].box", {}, 0, 0}};
  EXPECT_EQ(sw::run_name(vary, {"[1, 2, 3, 4]"}, 9), "map.polygons0.box=1-2-3-4_seed=9");
  vary[0].path = std::string(200, 'a');
  const std::string name = sw::run_name(vary, {"x"}, 1);
  EXPECT_LE(name.size(), 150u);
  EXPECT_NE(name, sw::run_name(vary, {"y"}, 1));
}

TEST(Sweep, EveryShippedSweepFileExpandsIntoGoodScenarios) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(AUTODRONE_SCENARIOS_DIR) / "sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const sw::SweepDef s = sw::load_sweep(e.path());
    const fs::path runs = fs::path(testing::TempDir()) / "shipped-sweep" / e.path().stem() / "runs";
    fs::create_directories(runs);
    std::size_t product = s.seeds.empty() ? 1 : s.seeds.size();
    for (const sw::Parameter& p : s.vary) product *= p.values.size();
    EXPECT_EQ(sw::make_runs(s, runs).size(), product) << e.path();
  }
  EXPECT_GE(files, 1);
}
