// The order journal: records as written and read back, a cut last record,
// a damaged one, and a replay that reaches the live run's state.
#include "journal.hpp"
#include "resume.hpp"

#include "autodrone/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace server = autodrone::server;
namespace sim = autodrone::sim;
namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / ("journal-" + name);
  fs::remove(p);
  return p;
}

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

server::Request order(const std::string& client, std::uint64_t id, double x, double y) {
  server::Request r;
  r.client_id = client, r.request_id = id, r.is_order = true;
  r.order.id = client + "-" + std::to_string(id);
  r.order.destination = {x, y};
  r.order.payload = 0.3;
  return r;
}

server::Request command(const std::string& name, double value = 0, std::int64_t steps = 0) {
  server::Request r;
  r.client_id = "ctl", r.request_id = static_cast<std::uint64_t>(std::hash<std::string>{}(name) % 1000), r.command = name, r.value = value, r.steps = steps;
  return r;
}

// A tiny world: one base, two drones, an open 60 m x 40 m map.
constexpr const char* kWorld = R"(name: journal-tiny
seed: 4
end_time: 3000
world: {width: 60, height: 40, cell: 2}
map:
  polygons:
    - {box: [24, 10, 30, 30], height: 100}
bases:
  - {name: home, position: [4, 4], drones: 2}
layers: [30]
)";

}  // namespace

TEST(Journal, RequestsRoundTripExactlyWithNonFiniteNumbers) {
  server::Request r = order("c", 7, 10.125, 1.0 / 3.0);
  r.order.deadline = 99.5;
  r.order.altitude = 12;
  r.order.priority = -3;
  r.order.payload = std::nan("");
  const server::Request back = server::request_from_json(server::request_json(r));
  EXPECT_EQ(back.client_id, "c");
  EXPECT_EQ(back.request_id, 7u);
  EXPECT_TRUE(back.is_order);
  EXPECT_EQ(back.order.id, "c-7");
  EXPECT_EQ(back.order.destination.y(), 1.0 / 3.0);  // bit for bit
  EXPECT_EQ(back.order.altitude, 12);
  EXPECT_EQ(back.order.deadline, 99.5);
  EXPECT_EQ(back.order.priority, -3);
  EXPECT_TRUE(std::isnan(back.order.payload));
  server::Request area = command("add_obstacle");
  area.polygon.points = {{1, 2}, {3, 4}, {5, -INFINITY}};
  area.polygon.height_m = 40;
  const server::Request a = server::request_from_json(server::request_json(area));
  EXPECT_FALSE(a.is_order);
  EXPECT_EQ(a.command, "add_obstacle");
  ASSERT_EQ(a.polygon.points.size(), 3u);
  EXPECT_EQ(a.polygon.points[2].y(), -INFINITY);
  EXPECT_EQ(a.polygon.height_m, 40);
}

TEST(Journal, WrittenAndReadBack) {
  const fs::path f = temp("written");
  {
    server::JournalWriter w(f, {"/s/a.yaml", 1234, 9}, server::JournalSync::always);
    w.request(0, order("c", 1, 10, 10));
    w.mark(50, 1.0, 3, 77);
    w.request(50, command("speed", 4));
    w.resumed(60, 1.2);
    EXPECT_EQ(w.records(), 5u);
    EXPECT_EQ(w.syncs(), 4u);  // the header, two requests, the resume; not the mark
  }
  const server::Journal j = server::read_journal(f);
  EXPECT_EQ(j.header.scenario, "/s/a.yaml");
  EXPECT_EQ(j.header.scenario_crc, 1234u);
  EXPECT_EQ(j.header.seed, 9u);
  ASSERT_EQ(j.records.size(), 4u);
  EXPECT_EQ(j.records[0].request.order.id, "c-1");
  EXPECT_EQ(j.records[1].kind, server::JournalRecord::Kind::mark);
  EXPECT_EQ(j.records[1].events, 3u);
  EXPECT_EQ(j.records[1].hash, 77u);
  EXPECT_EQ(j.records[2].step, 50u);
  EXPECT_EQ(j.records[2].request.value, 4);
  EXPECT_EQ(j.records[3].kind, server::JournalRecord::Kind::resumed);
  EXPECT_TRUE(j.cut.empty());
  EXPECT_EQ(j.whole_bytes, read(f).size());
}

TEST(Journal, ACutLastRecordIsLeftOffAndNamedAndTheWriterGoesOnAfterIt) {
  const fs::path f = temp("cut");
  {
    server::JournalWriter w(f, {"/s/a.yaml", 1, 2}, server::JournalSync::none);
    w.request(3, order("c", 1, 10, 10));
    w.request(4, order("c", 2, 12, 10));
  }
  const std::string whole = read(f);
  const std::size_t second = whole.rfind('\n', whole.size() - 2) + 1;  // the last line's start
  // A crash in the middle of the last write: half a line, no newline.
  fs::resize_file(f, second + 20);
  server::Journal j = server::read_journal(f);
  ASSERT_EQ(j.records.size(), 1u);
  EXPECT_EQ(j.whole_bytes, second);
  EXPECT_EQ(j.cut, "line 3 is cut (20 bytes after byte " + std::to_string(second) + "): read up to the last whole record");
  {
    server::JournalWriter w(f, j.whole_bytes, server::JournalSync::none);
    w.request(5, order("c", 3, 14, 10));
  }
  j = server::read_journal(f);
  ASSERT_EQ(j.records.size(), 2u);
  EXPECT_EQ(j.records[1].request.order.id, "c-3");
  EXPECT_TRUE(j.cut.empty());
  // A whole last line without its newline is cut too: the write did not end.
  std::ofstream(f, std::ios::app) << R"({"step":6,"mark":1,"events":0,"hash":0})";
  EXPECT_EQ(server::read_journal(f).records.size(), 2u);
  EXPECT_FALSE(server::read_journal(f).cut.empty());
}

TEST(Journal, DamageBeforeTheEndAndForeignFilesAreRefusedWithTheirLine) {
  const fs::path f = temp("damaged");
  {
    server::JournalWriter w(f, {"/s/a.yaml", 1, 2}, server::JournalSync::none);
    w.request(3, order("c", 1, 10, 10));
    w.request(4, order("c", 2, 12, 10));
  }
  std::string text = read(f);
  text[text.find("\"c-1\"")] = '#';
  std::ofstream(f, std::ios::trunc) << text;
  try {
    server::read_journal(f);
    FAIL() << "a damaged middle record was read";
  } catch (const server::JournalError& e) {
    EXPECT_EQ(std::string(e.what()), f.string() + ":2: not a journal record (the journal is damaged, not only cut)");
  }
  std::ofstream(f, std::ios::trunc) << "{\"hello\": 1}\n";
  EXPECT_THROW(server::read_journal(f), server::JournalError);
  std::ofstream(f, std::ios::trunc) << "";
  EXPECT_THROW(server::read_journal(f), server::JournalError);
  EXPECT_THROW(server::read_journal(temp("missing")), server::JournalError);
  EXPECT_THROW(server::JournalWriter(fs::path(testing::TempDir()) / "no-such-dir" / "j.jsonl", {"/s", 1, 2}, server::JournalSync::none),
               server::JournalError);
}

TEST(Journal, AReplayReachesTheLiveRunsStateWithItsOrdersAndCommands) {
  const sim::ScenarioDef sc = sim::parse_scenario(kWorld, "inline.yaml", ".");
  const fs::path f = temp("replay");
  server::RunState run;
  server::Pace pace;
  server::Controls controls{run, pace};
  sim::World live(sc);
  std::uint64_t events = 0;
  std::vector<std::string> refusals;
  {
    server::JournalWriter w(f, {"inline.yaml", 0, sc.seed}, server::JournalSync::none);
    // Requests at three moments, a mark with the state hash after each burst.
    const std::vector<std::pair<std::uint64_t, server::Request>> at{
        {10, order("a", 1, 50, 30)}, {10, order("b", 1, 40, 5)}, {400, order("a", 2, 27, 20)},  // the last is inside the tower: refused
        {400, command("speed", 5)}, {900, command("pause")}, {900, command("step", 0, 30)}, {900, order("a", 3, 50, 5)}};
    std::size_t next = 0;
    while (live.steps() < 2000) {
      while (next < at.size() && at[next].first == live.steps()) {
        w.request(live.steps(), at[next].second);
        const std::string why = server::apply_request(live, controls, at[next].second);
        if (!why.empty()) refusals.push_back(why);
        ++next;
      }
      live.step();
      events += live.step_events().size();
      if (live.steps() % 250 == 0) w.mark(live.steps(), live.time(), events, live.state_hash());
    }
  }
  ASSERT_EQ(refusals.size(), 1u);
  server::RunState run2;
  server::Pace pace2;
  server::Controls controls2{run2, pace2};
  sim::World resumed(sc);
  std::uint64_t logged = 0;
  const server::Replayed rep = server::replay_journal(resumed, controls2, server::read_journal(f), [&](std::span<const sim::Event> e) { logged += e.size(); });
  EXPECT_EQ(resumed.steps(), 2000u);
  EXPECT_EQ(resumed.state_hash(), live.state_hash());
  EXPECT_EQ(rep.events, events);
  EXPECT_EQ(logged, events);
  EXPECT_EQ(rep.marks_checked, 8u);
  EXPECT_EQ(rep.requests, 7u);
  EXPECT_EQ(rep.orders, 4u);
  EXPECT_EQ(rep.accepted_orders, 3u);
  ASSERT_EQ(rep.answers.size(), 7u);
  EXPECT_EQ(rep.answers[2].second, refusals[0]);  // the same refusal, for the ledger
  EXPECT_TRUE(run2.paused);                       // the commands' effects
  EXPECT_EQ(run2.speed, 5);
  EXPECT_EQ(resumed.counters().orders, live.counters().orders);
  // A journal that does not fit the world (slower drones here) is refused at its first mark.
  sim::ScenarioDef other = sc;
  other.drone.cruise_speed = 8;
  sim::World wrong(other);
  server::RunState run3;
  server::Controls controls3{run3, pace2};
  EXPECT_THROW(server::replay_journal(wrong, controls3, server::read_journal(f), [](std::span<const sim::Event>) {}), server::JournalError);
}
