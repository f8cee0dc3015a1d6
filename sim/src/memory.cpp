// Room: memory (see memory.hpp).
#include "memory.hpp"

#include <atomic>
#include <bit>
#include <algorithm>
#include <cmath>
#include <span>

namespace autodrone::sim {
namespace {
std::atomic<std::uint64_t> next_memory_id{1};
constexpr float kNever = -std::numeric_limits<float>::infinity();
}  // namespace

PerceivedLayer::Chunk::Chunk() {
  for (float& s : seen_at) s = kNever;
}

PerceivedLayer::PerceivedLayer(int width, int height)
    : width_(width), height_(height), tiles_x_((width + kTile - 1) / kTile), tiles_y_((height + kTile - 1) / kTile),
      chunks_x_((width + kChunk - 1) / kChunk), chunks_y_((height + kChunk - 1) / kChunk),
      chunks_(static_cast<std::size_t>(chunks_x_) * static_cast<std::size_t>(chunks_y_)), id_(next_memory_id++) {}

PerceivedLayer::Chunk* PerceivedLayer::chunk(int x, int y) const {
  return chunks_[static_cast<std::size_t>(y / kChunk) * static_cast<std::size_t>(chunks_x_) + static_cast<std::size_t>(x / kChunk)].get();
}

bool PerceivedLayer::blocked(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
  const Chunk* c = chunk(x, y);
  if (!c) return false;
  const int tile = (y % kChunk / kTile) * 8 + (x % kChunk / kTile), bit = (y % kTile) * kTile + (x % kTile);
  return (c->bits[tile] >> bit & 1) != 0;
}

bool PerceivedLayer::see(int x, int y, bool is_blocked, double now) {
  auto& slot = chunks_[static_cast<std::size_t>(y / kChunk) * static_cast<std::size_t>(chunks_x_) + static_cast<std::size_t>(x / kChunk)];
  if (!slot) {
    if (!is_blocked) return false;  // free and never seen blocked: nothing to keep
    slot = std::make_unique<Chunk>();
  }
  const int tile = (y % kChunk / kTile) * 8 + (x % kChunk / kTile), bit = (y % kTile) * kTile + (x % kTile);
  slot->seen_at[tile] = static_cast<float>(now);
  const std::uint64_t mask = std::uint64_t{1} << bit, was = slot->bits[tile];
  slot->bits[tile] = is_blocked ? was | mask : was & ~mask;
  if (slot->bits[tile] == was) return false;
  ++revision_;
  // A log longer than the map's tiles costs more to read than comparing them all.
  if (log_.size() >= static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_)) {
    log_.clear();
    log_start_ = revision_ - 1;
  }
  log_.emplace_back(revision_, static_cast<std::uint32_t>((y / kTile) * tiles_x_ + x / kTile));
  return true;
}

bool PerceivedLayer::tiles_changed_since(std::uint64_t since, std::vector<std::uint32_t>& tiles) const {
  if (since < log_start_) return false;
  auto it = std::upper_bound(log_.begin(), log_.end(), since, [](std::uint64_t r, const auto& e) { return r < e.first; });
  for (; it != log_.end(); ++it) tiles.push_back(it->second);
  return true;
}

std::uint64_t PerceivedLayer::tile_bits(int tx, int ty, double forget_before) const {
  const Chunk* c = chunk(tx * kTile, ty * kTile);
  if (!c) return 0;
  const int tile = (ty % 8) * 8 + (tx % 8);
  return c->seen_at[tile] < forget_before ? 0 : c->bits[tile];
}

bool PerceivedLayer::has_blockages_seen_before(double before) const {
  for (const auto& c : chunks_)
    if (c)
      for (int t = 0; t < 64; ++t)
        if (c->bits[t] && c->seen_at[t] < before) return true;
  return false;
}

std::size_t PerceivedLayer::bytes() const {
  std::size_t n = chunks_.size() * sizeof(chunks_[0]);
  for (const auto& c : chunks_)
    if (c) n += sizeof(Chunk);
  return n;
}

MemoryPlanner::MemoryPlanner(int width, int height, double cell_m, double clearance_m, std::size_t budget_bytes)
    : width_(width), height_(height), cell_m_(cell_m) {
  def_.clearance_m = clearance_m;
  // A planner costs about 10 bytes a cell (the grid as given and inflated,
  // the occupancy runs, the corner classes), 12 on maps of up to some 300 Ki
  // lattice points (512 x 512), where it keeps a 16-bit run table, and grows
  // with the edges its searches cache.
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t lattice = static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height);
  const std::size_t per_planner = std::max<std::size_t>(1, cells * (lattice <= 300 * 1024 ? 12 : 10));
  capacity_ = std::clamp<std::size_t>(budget_bytes / per_planner, 1, 16);
}

planner::Planner& MemoryPlanner::load(const PerceivedLayer& memory, double forget_before) {
  Slot* slot = nullptr;
  for (Slot& s : slots_)
    if (s.memory == memory.id()) slot = &s;
  if (!slot && slots_.size() < capacity_) {
    slots_.emplace_back();
    slot = &slots_.back();
    slot->held.assign(static_cast<std::size_t>(memory.tiles_x()) * static_cast<std::size_t>(memory.tiles_y()), 0);
    slot->planner = std::make_unique<planner::Planner>(planner::Grid(width_, height_, cell_m_), def_);
  }
  if (!slot) slot = &*std::min_element(slots_.begin(), slots_.end(), [](const Slot& a, const Slot& b) { return a.used < b.used; });
  slot->used = ++clock_;
  if (slot->memory != memory.id() || slot->revision != memory.revision() || slot->forget != forget_before) fill(*slot, memory, forget_before);
  return *slot->planner;
}

void MemoryPlanner::fill(Slot& slot, const PerceivedLayer& memory, double forget_before) {
  const int tx_n = memory.tiles_x(), ty_n = memory.tiles_y(), T = PerceivedLayer::kTile;
  // The cells where the memory differs from what the planner holds.
  std::vector<planner::CellChange> changes;
  auto compare = [&](int tx, int ty) {
    std::uint64_t& have = slot.held[static_cast<std::size_t>(ty) * static_cast<std::size_t>(tx_n) + static_cast<std::size_t>(tx)];
    const std::uint64_t want = memory.tile_bits(tx, ty, forget_before);
    for (std::uint64_t diff = want ^ have; diff; diff &= diff - 1) {
      const int bit = std::countr_zero(diff);
      const int x = tx * T + bit % T, y = ty * T + bit / T;
      if (x < width_ && y < height_) changes.push_back({{x, y}, (want >> bit & 1) != 0, 1e9});
    }
    have = want;
  };
  // The same memory seen the same way, some revisions on: only the tiles its
  // log names can differ (a fleet's memory changes at every drone's stop, and
  // comparing the whole map each time would cost more than the planning).
  std::vector<std::uint32_t> tiles;
  const bool same_view = slot.memory == memory.id() && slot.forget == forget_before && !std::isfinite(forget_before);
  if (same_view && memory.tiles_changed_since(slot.revision, tiles)) {
    for (std::uint32_t t : tiles) compare(static_cast<int>(t % static_cast<std::uint32_t>(tx_n)), static_cast<int>(t / static_cast<std::uint32_t>(tx_n)));
  } else {
    for (int ty = 0; ty < ty_n; ++ty)
      for (int tx = 0; tx < tx_n; ++tx) compare(tx, ty);
  }
  // The same memory some stops on is updated: its planner keeps the edges its
  // searches cached. Another memory differing in more than a small share of
  // the map is cheaper to build afresh (and as exact).
  const bool another = slot.memory != memory.id();
  if (another && changes.size() * 512 > static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) {
    planner::Grid g(width_, height_, cell_m_);
    for (int ty = 0; ty < ty_n; ++ty)
      for (int tx = 0; tx < tx_n; ++tx)
        for (std::uint64_t b = slot.held[static_cast<std::size_t>(ty) * static_cast<std::size_t>(tx_n) + static_cast<std::size_t>(tx)]; b; b &= b - 1) {
          const int bit = std::countr_zero(b), x = tx * T + bit % T, y = ty * T + bit / T;
          if (x < width_ && y < height_) g.set(x, y, true, 1e9);
        }
    slot.planner = std::make_unique<planner::Planner>(g, def_);
  } else if (!changes.empty()) {
    // Planner::update re-inflates the box round the cells it is given: one
    // call per chunk keeps those boxes small when the changes are scattered
    // (the stops of many drones sharing a memory).
    const int C = PerceivedLayer::kChunk;
    auto chunk_of = [&](const planner::CellChange& c) { return (c.cell.y / C) * (width_ / C + 1) + c.cell.x / C; };
    std::stable_sort(changes.begin(), changes.end(), [&](const auto& a, const auto& b) { return chunk_of(a) < chunk_of(b); });
    for (std::size_t i = 0; i < changes.size();) {
      std::size_t j = i + 1;
      while (j < changes.size() && chunk_of(changes[j]) == chunk_of(changes[i])) ++j;
      slot.planner->update(std::span<const planner::CellChange>(changes.data() + i, j - i));
      i = j;
    }
  }
  slot.memory = memory.id();
  slot.revision = memory.revision();
  slot.forget = forget_before;
}

}  // namespace autodrone::sim
