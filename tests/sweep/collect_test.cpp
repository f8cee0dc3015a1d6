#include "autodrone/sweep/collect.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace sw = autodrone::sweep;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), {}};
}
// Two parameters (2 x 2 points) and two seeds; reports with delivered = drones * 10 + seed.
struct Study {
  fs::path dir = fs::path(testing::TempDir()) / ("collect-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
  sw::Plan plan;
  Study() {
    fs::remove_all(dir);
    plan.parameters = {"bases[0].drones", "layer_choice"};
    plan.metrics = {"delivered", "planner.us_p99"};
    for (int drones : {10, 50})
      for (const char* choice : {"fewest_cells", "shortest"})
        for (int seed : {1, 2}) {
          const std::string name = std::to_string(drones) + choice + std::to_string(seed);
          plan.runs.push_back({name, {std::to_string(drones), choice}, static_cast<std::uint64_t>(seed), "name: x\n"});
        }
    sw::write_plan(dir, plan);
    for (const sw::RunDef& r : plan.runs) {
      const int drones = std::stoi(r.values[0]);
      if (drones == 50 && r.values[1] == "shortest" && r.seed == 2) {  // this one crashed
        sw::write_exit(sw::run_files(dir, r.name), "signal 6", 0.1);
        continue;
      }
      std::ofstream(sw::run_files(dir, r.name).report)
          << R"({"scenario": "x", "expect_failed": [], "interrupted": null, "delivered": )" << drones * 10 + static_cast<int>(r.seed)
          << R"(, "planner": {"us_p99": 7.5}})";
      sw::write_exit(sw::run_files(dir, r.name), "exit 0", 0.1);
    }
  }
};
}  // namespace

TEST(Collect, MetricsByTheirDottedPath) {
  const nlohmann::json r = nlohmann::json::parse(R"({"delivered": 3, "planner": {"us_p99": 7.5}, "scenario": "x"})");
  EXPECT_EQ(sw::report_metric(r, "delivered"), 3.0);
  EXPECT_EQ(sw::report_metric(r, "planner.us_p99"), 7.5);
  EXPECT_FALSE(sw::report_metric(r, "scenario"));  // not a number
  EXPECT_FALSE(sw::report_metric(r, "planner.calls"));
}

TEST(Collect, RowsPerRunAndMeanAndSpreadPerPoint) {
  Study s;
  const sw::Collection c = sw::collect(s.dir, s.plan);
  ASSERT_EQ(c.runs.size(), 8u);
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.runs[7].state, sw::RunState::failed);
  EXPECT_FALSE(c.runs[7].metrics[0]);
  const sw::Spread& a = c.points[0].metrics[0];  // 10 drones, fewest_cells: 101 and 102
  EXPECT_EQ(a.n, 2);
  EXPECT_DOUBLE_EQ(a.mean, 101.5);
  EXPECT_NEAR(a.sd, 0.70710678, 1e-6);
  EXPECT_EQ(a.min, 101);
  EXPECT_EQ(a.max, 102);
  EXPECT_EQ(c.points[3].runs, 1);  // 50 drones, shortest: one of two seeds has a report
  EXPECT_EQ(c.points[3].metrics[0].sd, 0);
}

TEST(Collect, TablesAndPlots) {
  Study s;
  const sw::Collection c = sw::collect(s.dir, s.plan);
  sw::write_tables(s.dir, s.plan, c);
  const std::string runs = read(s.dir / "runs.csv");
  EXPECT_EQ(runs.substr(0, runs.find('\n')), "run,bases[0].drones,layer_choice,seed,state,exit,delivered,planner.us_p99");
  EXPECT_NE(runs.find("\n10fewest_cells1,10,fewest_cells,1,done,exit 0,101,7.5\n"), std::string::npos);
  EXPECT_NE(runs.find("\n50shortest2,50,shortest,2,failed,signal 6,,\n"), std::string::npos);
  const std::string summary = read(s.dir / "summary.csv");
  EXPECT_NE(summary.find("10,fewest_cells,2,101.5,0.7071067812,101,102,7.5,0,7.5,7.5\n"), std::string::npos) << summary;
  // Numeric parameter: a line per layer_choice.
  const std::string stem = sw::plot(s.dir, s.plan, c, "delivered", "bases[0].drones");
  EXPECT_EQ(stem, "delivered-vs-bases0_drones");
  const std::string svg = read(s.dir / (stem + ".svg"));
  EXPECT_NE(svg.find(">layer_choice=fewest_cells<"), std::string::npos);
  EXPECT_NE(svg.find(">layer_choice=shortest<"), std::string::npos);
  EXPECT_TRUE(fs::exists(s.dir / (stem + ".png")));
  // Text parameter: a categorical axis.
  const std::string by_choice = read(s.dir / (sw::plot(s.dir, s.plan, c, "delivered", "layer_choice") + ".svg"));
  EXPECT_NE(by_choice.find(">shortest<"), std::string::npos);
  EXPECT_NE(by_choice.find(">bases[0].drones=50<"), std::string::npos);
  EXPECT_THROW(sw::plot(s.dir, s.plan, c, "energy_wh", "layer_choice"), std::runtime_error);
  EXPECT_THROW(sw::plot(s.dir, s.plan, c, "delivered", "seed"), std::runtime_error);
}

TEST(Collect, QuotesFieldsThatNeedIt) {
  Study s;
  s.plan.parameters = {"layers", "x"};
  s.plan.runs = {{"r", {"[30, 60]", "say \"hi\""}, 1, "name: r\n"}};
  sw::write_plan(s.dir, s.plan);
  sw::write_tables(s.dir, s.plan, sw::collect(s.dir, s.plan));
  EXPECT_NE(read(s.dir / "runs.csv").find("\nr,\"[30, 60]\",\"say \"\"hi\"\"\",1,pending,,,\n"), std::string::npos) << read(s.dir / "runs.csv");
}
