// Room: memory. What is kept of a perceived layer (bits, times, forgetting)
// and the shared planners that plan through memories.
#include "memory.hpp"

#include <gtest/gtest.h>

#include <random>

namespace autodrone::sim {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

TEST(Memory, KeepsWhatWasSeenBlockedAndNothingElse) {
  PerceivedLayer m(100, 70);
  EXPECT_EQ(m.tiles_x(), 13);
  EXPECT_EQ(m.tiles_y(), 9);
  const std::size_t empty = m.bytes();
  EXPECT_FALSE(m.see(5, 5, false, 1.0));  // free where nothing was: nothing to keep
  EXPECT_EQ(m.bytes(), empty);
  EXPECT_TRUE(m.see(70, 65, true, 2.0));
  EXPECT_TRUE(m.blocked(70, 65));
  EXPECT_FALSE(m.blocked(71, 65));
  EXPECT_FALSE(m.blocked(-1, 0));
  EXPECT_FALSE(m.see(70, 65, true, 3.0));  // the same again: no change, no new revision
  EXPECT_EQ(m.revision(), 1u);
  EXPECT_TRUE(m.see(70, 65, false, 4.0));  // seen free now
  EXPECT_FALSE(m.blocked(70, 65));
  EXPECT_EQ(m.revision(), 2u);
  // One chunk of 64 x 64 cells was allocated for it.
  EXPECT_GT(m.bytes(), empty);
  EXPECT_LT(m.bytes(), empty + 1024);
}

TEST(Memory, ForgetsBlockagesNotSeenLately) {
  PerceivedLayer m(64, 64);
  m.see(3, 2, true, 10.0);   // tile (0, 0), bit 2 * 8 + 3
  m.see(12, 0, true, 100.0); // tile (1, 0), bit 4
  EXPECT_EQ(m.tile_bits(0, 0, kNever), std::uint64_t{1} << 19);
  EXPECT_EQ(m.tile_bits(0, 0, 50.0), 0u);  // last seen at 10 s: forgotten
  EXPECT_EQ(m.tile_bits(1, 0, 50.0), std::uint64_t{1} << 4);
  EXPECT_TRUE(m.has_blockages_seen_before(50.0));
  EXPECT_FALSE(m.has_blockages_seen_before(5.0));
  m.see(4, 4, false, 60.0);  // looking at the tile again refreshes it
  EXPECT_FALSE(m.has_blockages_seen_before(50.0));
}

TEST(Memory, ABlockedMapOf1024SquaredCellsFitsIn200Kilobytes) {
  PerceivedLayer m(1024, 1024);
  for (int y = 0; y < 1024; ++y)
    for (int x = 0; x < 1024; ++x) m.see(x, y, (x * 7 + y * 3) % 5 == 0, 1.0);
  EXPECT_LT(m.bytes(), std::size_t{200} << 10);  // 256 chunks of 768 bytes
}

// A 40 x 20 grid of 1 m cells with a wall at x = 20 from y = 0 to 15.
void see_wall(PerceivedLayer& m, double now) {
  for (int y = 0; y < 16; ++y) m.see(20, y, true, now);
}

TEST(Memory, PlansThroughAMemoryAsThroughTheSameGrid) {
  PerceivedLayer m(40, 20);
  see_wall(m, 0);
  planner::Grid g(40, 20, 1.0);
  for (int y = 0; y < 16; ++y) g.set(20, y, true);
  planner::PlannerDef def;
  def.clearance_m = 0.5;
  planner::Planner reference(g, def);
  MemoryPlanner mp(40, 20, 1.0, 0.5);
  const planner::PlanResult a = mp.load(m).plan({5, 5}, {35, 5});
  const planner::PlanResult b = reference.plan({5, 5}, {35, 5});
  ASSERT_TRUE(a.found());
  EXPECT_NEAR(a.length, b.length, 1e-9);
  EXPECT_GT(a.length, 30.5);  // round the wall's top
}

TEST(Memory, TakesTurnsBetweenMemoriesWithinItsBudget) {
  PerceivedLayer walled(40, 20), open(40, 20);
  see_wall(walled, 0);
  // Room for one planner only: the memories take turns in it.
  MemoryPlanner mp(40, 20, 1.0, 0.5, 40 * 20 * 12);
  EXPECT_EQ(mp.capacity(), 1u);
  for (int round = 0; round < 3; ++round) {
    EXPECT_GT(mp.load(walled).plan({5, 5}, {35, 5}).length, 30.5);
    EXPECT_NEAR(mp.load(open).plan({5, 5}, {35, 5}).length, 30, 1e-9);
  }
  // A blockage last seen before the cutoff is left out: the way is straight.
  EXPECT_NEAR(mp.load(walled, 1.0).plan({5, 5}, {35, 5}).length, 30, 1e-9);
  EXPECT_GT(mp.load(walled).plan({5, 5}, {35, 5}).length, 30.5);
}

TEST(Memory, LoadsOnlyTheTilesItsLogNamesAndStaysExact) {
  // Random sightings in batches; after each the held planner must plan as a
  // fresh one built from the memory's bits. The log is compacted on the way
  // (it may not grow past the number of tiles), so both ways of loading run.
  PerceivedLayer m(40, 24);
  MemoryPlanner mp(40, 24, 1.0, 0.5);
  std::mt19937 rng(3);
  std::vector<std::uint32_t> tiles;
  for (int batch = 0; batch < 30; ++batch) {
    const std::uint64_t before = m.revision();
    for (int k = 0; k < 12; ++k) {
      const int x = static_cast<int>(rng() % 40), y = static_cast<int>(rng() % 24);
      if ((x < 3 && y < 3) || (x > 36 && y > 20)) continue;  // keep the endpoints free
      m.see(x, y, rng() % 3 != 0, batch);
    }
    tiles.clear();
    if (m.tiles_changed_since(before, tiles)) {
      EXPECT_LE(tiles.size(), static_cast<std::size_t>(m.revision() - before));
    }
    planner::Grid g(40, 24, 1.0);
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 40; ++x)
        if (m.blocked(x, y)) g.set(x, y, true);
    planner::PlannerDef def;
    def.clearance_m = 0.5;
    planner::Planner fresh(g, def);
    const planner::PlanResult a = mp.load(m).plan({1, 1}, {38.5, 22.5}), b = fresh.plan({1, 1}, {38.5, 22.5});
    ASSERT_EQ(a.status, b.status) << "batch " << batch;
    if (a.found()) {
      EXPECT_NEAR(a.length, b.length, 1e-9) << "batch " << batch;
    }
  }
  EXPECT_FALSE(m.tiles_changed_since(0, tiles));  // compacted: the log no longer reaches back to the start
}

}  // namespace
}  // namespace autodrone::sim
