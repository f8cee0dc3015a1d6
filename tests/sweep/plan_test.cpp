#include "autodrone/sweep/plan.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace sw = autodrone::sweep;
namespace fs = std::filesystem;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("plan-" + name);
  fs::remove_all(d);
  return d;
}
sw::Plan two_runs() {
  sw::Plan p;
  p.sweep_file = "/s/study.yaml";
  p.parameters = {"layers"};
  p.metrics = {"delivered"};
  p.options.server = "/bin/autodrone-server";
  p.runs = {{"a", {"[30]"}, 1, "name: a\n"}, {"b", {"[60]"}, 1, "name: b\n"}};
  return p;
}
const char* kReport = R"({"scenario": "a", "expect_failed": [], "interrupted": null, "delivered": 3})";
}  // namespace

TEST(Plan, WritesAndReadsBack) {
  const fs::path d = fresh("roundtrip");
  sw::write_plan(d, two_runs());
  const sw::Plan p = sw::read_plan(d);
  EXPECT_EQ(p.parameters, (std::vector<std::string>{"layers"}));
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[1].name, "b");
  EXPECT_EQ(p.runs[1].values[0], "[60]");
  EXPECT_EQ(p.options.server, "/bin/autodrone-server");
  std::ifstream in(sw::run_files(d, "a").scenario);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "name: a\n");
  EXPECT_THROW(sw::read_plan(fresh("none")), std::runtime_error);
}

TEST(Plan, AChangedScenarioLosesItsOldOutputsAndAnUnchangedOneKeepsThem) {
  const fs::path d = fresh("change");
  sw::Plan p = two_runs();
  sw::write_plan(d, p);
  for (const char* n : {"a", "b"}) {
    std::ofstream(sw::run_files(d, n).report) << kReport;
    sw::write_exit(sw::run_files(d, n), "exit 0", 1.5);
  }
  p.runs[1].scenario = "name: b\nseed: 2\n";
  sw::write_plan(d, p);
  EXPECT_EQ(sw::run_status(d, "a").state, sw::RunState::done);
  EXPECT_EQ(sw::run_status(d, "b").state, sw::RunState::pending);
  EXPECT_FALSE(fs::exists(sw::run_files(d, "b").report));
}

TEST(Plan, TheStateComesFromTheExitFileAndAWholeReport) {
  const fs::path d = fresh("state");
  sw::write_plan(d, two_runs());
  const sw::RunFiles f = sw::run_files(d, "a");
  EXPECT_EQ(sw::run_status(d, "a").state, sw::RunState::pending);
  std::ofstream(f.report) << kReport;
  sw::write_exit(f, "exit 1", 2.0);
  EXPECT_EQ(sw::run_status(d, "a").state, sw::RunState::expect_failed);
  EXPECT_EQ(sw::run_status(d, "a").exit, "exit 1");
  EXPECT_DOUBLE_EQ(sw::run_status(d, "a").wall_s, 2.0);
  sw::write_exit(f, "signal 11", 2.0);
  EXPECT_EQ(sw::run_status(d, "a").state, sw::RunState::failed);
  sw::write_exit(f, "exit 0", 2.0);
  std::ofstream(f.report) << std::string(kReport).substr(0, 30);  // cut mid-write
  EXPECT_FALSE(sw::report_is_whole(f.report));
  EXPECT_EQ(sw::run_status(d, "a").state, sw::RunState::failed);
  std::ofstream(f.report) << R"({"scenario": "a", "expect_failed": [], "interrupted": "a signal"})";
  EXPECT_FALSE(sw::report_is_whole(f.report));  // stopped early: not a whole run
  std::ofstream(f.report) << kReport;
  EXPECT_TRUE(sw::report_is_whole(f.report));
}
