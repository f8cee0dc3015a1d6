#pragma once
// Room: memory. What a drone (or, with `memory: fleet`, the fleet) has
// perceived of one layer, kept as bits, and the one planner per layer that
// plans through it.
//
// A memory stores only the cells it saw blocked and when it last saw them:
// one bit a cell and one time per tile of 8 x 8 cells, in chunks of 64 x 64
// cells allocated where something was seen. A 1024 x 1024 map refined 4x
// (16 M cells) costs at most 3 MB a layer, however much is flown. Planning
// through a memory loads it into the layer's shared planner (MemoryPlanner):
// the cells where it differs from what the planner holds are applied as an
// update, or the planner is rebuilt when they are many. The unseen is free
// (the free-space assumption), and so is what was seen free.

#include <autodrone/planner/planner.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace autodrone::sim {

/// What was perceived of one layer: blocked cells and when each tile was last seen.
class PerceivedLayer {
 public:
  static constexpr int kTile = 8;    ///< cells on a tile's side: one 64-bit word
  static constexpr int kChunk = 64;  ///< cells on a chunk's side: 8 x 8 tiles, allocated on first sight

  /// An empty memory of a width x height cell grid (cells > 0).
  PerceivedLayer(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Tiles along x and y.
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }

  /// Whether cell (x, y) was seen blocked (false outside the grid and where never seen).
  bool blocked(int x, int y) const;
  /// Records what was seen of cell (x, y) at time `now` (s); returns whether it changed.
  bool see(int x, int y, bool is_blocked, double now);
  /// The blocked bits of tile (tx, ty) as remembered, leaving out blockages
  /// last seen before `forget_before` s (bit i: cell (i % 8, i / 8) of the tile).
  std::uint64_t tile_bits(int tx, int ty, double forget_before) const;
  /// Whether any tile holds blockages last seen before `before` s.
  bool has_blockages_seen_before(double before) const;
  /// Increments whenever a cell's bit changes (not when only a time does).
  std::uint64_t revision() const { return revision_; }
  /// Appends to `tiles` the tiles (ty * tiles_x + tx) whose bits changed after
  /// revision `since`, perhaps some twice; false if the log no longer reaches
  /// back that far (then every tile must be compared).
  bool tiles_changed_since(std::uint64_t since, std::vector<std::uint32_t>& tiles) const;
  /// Bytes held (the chunks and their table).
  std::size_t bytes() const;
  /// Unique among the memories of a process, for MemoryPlanner to tell them apart.
  std::uint64_t id() const { return id_; }

 private:
  struct Chunk {
    std::uint64_t bits[64] = {};  // one word per tile, tiles in row order
    float seen_at[64];            // s, per tile; -inf: never seen
    Chunk();
  };
  Chunk* chunk(int x, int y) const;
  int width_, height_, tiles_x_, tiles_y_, chunks_x_, chunks_y_;
  std::vector<std::unique_ptr<Chunk>> chunks_;
  std::uint64_t revision_ = 0;
  std::uint64_t id_;
  // The tiles changed, with the revision each change made; from log_start_ on.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> log_;
  std::uint64_t log_start_ = 0;
};

/// The planners of one layer that plan through memories: a few planners over
/// the whole map at the planning precision with the drones' clearance, each
/// holding the memory it loaded last, so that memories take turns in them.
/// Their number is bounded by a budget of bytes, not by the fleet: a drone
/// whose memory is not held takes the planner used least recently, which
/// loads it (an update where few cells differ, else a rebuild).
class MemoryPlanner {
 public:
  /// Planners for a width x height grid of cells of `cell_m` m keeping
  /// `clearance_m`, as many as fit in `budget_bytes` (at least one).
  MemoryPlanner(int width, int height, double cell_m, double clearance_m, std::size_t budget_bytes = std::size_t{256} << 20);

  /// A planner holding `memory` as remembered, blockages last seen before
  /// `forget_before` s left out. Cheap when one already holds it. Valid
  /// until the next call.
  planner::Planner& load(const PerceivedLayer& memory, double forget_before = -std::numeric_limits<double>::infinity());

  /// How many planners the budget allows.
  std::size_t capacity() const { return capacity_; }

 private:
  struct Slot {
    std::unique_ptr<planner::Planner> planner;
    std::vector<std::uint64_t> held;  // the bits the planner holds, per tile
    std::uint64_t memory = 0;         // id of the memory held (0: none)
    std::uint64_t revision = 0;
    double forget = 0;
    std::uint64_t used = 0;           // when last loaded (a counter: deterministic)
  };
  void fill(Slot& slot, const PerceivedLayer& memory, double forget_before);
  planner::PlannerDef def_;
  int width_, height_;
  double cell_m_;
  std::size_t capacity_;
  std::vector<Slot> slots_;
  std::uint64_t clock_ = 0;
};

}  // namespace autodrone::sim
