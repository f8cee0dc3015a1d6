// Writes scenarios/paper/: one scenario per map size of the paper's experiments
// (Jana & Jana, section "Simulation results"), with layouts of our own of the
// same size and obstacle count. Obstacles are placed as seeded random blobs
// until the count is exact, and a seed is kept only if S (the centre of the
// bottom-left cell) reaches D (the top-right cell's centre) without the
// diagonal squeeze, so the simulated drone can fly it too. Beside each
// scenario: the expected shortest path (planner, exact), and an SVG in docs/.
// Run from the repository root: build/bin/autodrone-paper-layouts
#include "autodrone/planner/planner.hpp"
#include "autodrone/planner/svg.hpp"

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace ap = autodrone::planner;

struct Spec {
  const char* name;
  int width, height;  // cells
  double cell;        // units (metres) per cell side
  int obstacles;      // blocked cells
  const char* what;
};

int main() {
  const Spec specs[] = {
      {"grid-6x4", 6, 4, 3, 5, "6 x 4 cells of 3 units, 5 obstacles (the paper's Fig. 3a size)"},
      {"grid-7x8", 7, 8, 2, 25, "7 x 8 cells of 2 units, 25 obstacles"},
      {"grid-30x20", 30, 20, 1, 200, "30 x 20 unit cells, 200 obstacles"},
      {"grid-70x90", 70, 90, 1, 2500, "70 x 90 unit cells, 2 500 obstacles (about 40 %)"},
      {"grid-100x150", 100, 150, 1, 7000, "100 x 150 unit cells, 7 000 obstacles (about 47 %)"},
  };
  for (const Spec& sp : specs) {
    for (std::uint64_t seed = 1;; ++seed) {
      std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(sp.width) * 31 + static_cast<std::uint64_t>(sp.height));
      ap::Grid g(sp.width, sp.height, sp.cell);
      int placed = 0;
      auto protected_cell = [&](int x, int y) { return (x == 0 && y == 0) || (x == sp.width - 1 && y == sp.height - 1); };
      while (placed < sp.obstacles) {
        // A blob: a random rectangle up to a fifth of the map's side, filled cell by cell.
        const int bw = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(std::max(1, sp.width / 5)));
        const int bh = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(std::max(1, sp.height / 5)));
        const int x0 = static_cast<int>(rng() % static_cast<std::uint64_t>(sp.width)), y0 = static_cast<int>(rng() % static_cast<std::uint64_t>(sp.height));
        for (int y = y0; y < std::min(sp.height, y0 + bh) && placed < sp.obstacles; ++y)
          for (int x = x0; x < std::min(sp.width, x0 + bw) && placed < sp.obstacles; ++x)
            if (!g.blocked(x, y) && !protected_cell(x, y)) { g.set(x, y, true); ++placed; }
      }
      const ap::Vec2 s(0.5 * sp.cell, 0.5 * sp.cell), d((sp.width - 0.5) * sp.cell, (sp.height - 0.5) * sp.cell);
      ap::PlannerDef strict;
      strict.allow_squeeze = false;
      if (!ap::Planner(g, strict).plan(s, d).found()) continue;
      const ap::PlanResult r = ap::Planner(g).plan(s, d);
      if (r.waypoints.size() < 3) continue;  // a straight line shows no planning
      std::ostringstream rows;
      for (int y = sp.height - 1; y >= 0; --y) {
        rows << "    ";
        for (int x = 0; x < sp.width; ++x) rows << (g.blocked(x, y) ? '#' : '.');
        rows << "\n";
      }
      const std::string base = std::string("scenarios/paper/") + sp.name;
      std::ofstream y(base + ".yaml");
      y << "# " << sp.what << ": a layout of our own (tools/paper_layouts.cpp, seed " << seed << ").\n"
        << "# One drone flies from S (bottom-left cell) to D (top-right cell) and back. The\n"
        << "# drone is nearly a point, as in the paper. The planner's shortest S-D path is\n"
        << "# pinned in " << sp.name << ".expected.json and checked by tests/scenarios.\n"
        << "name: paper-" << sp.name << "\nseed: 1\nend_time: 3600\n"
        << "world: {cell: " << sp.cell << "}\nmap:\n  rows: |\n" << rows.str()
        << "bases:\n  - {name: S, position: [" << s.x() << ", " << s.y() << "], drones: 1}\n"
        << "drone: {radius: 0.1, cruise_speed: 5, acceleration: 2}\nclearance: 0.05\n"
        << "perception: {radius: " << std::max(20.0, 0.5 * std::max(sp.width, sp.height) * sp.cell) << ", time: 1}\nlayers: [30]\n"
        << "orders:\n  - {id: S-to-D, to: [" << d.x() << ", " << d.y() << "], payload: 0.2}\n"
        << "expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0}\n";
      std::ofstream e(base + ".expected.json");
      e.precision(12);
      e << "{\"from\": [" << s.x() << ", " << s.y() << "], \"to\": [" << d.x() << ", " << d.y() << "], \"length\": " << r.length
        << ", \"deflections\": " << r.waypoints.size() - 2 << "}\n";
      ap::SvgDef def;
      def.title = std::string(sp.what) + ": shortest path " + std::to_string(r.length).substr(0, 7) + " units";
      std::ofstream(std::string("docs/paper-") + sp.name + ".svg") << ap::render_svg(g, {{r.waypoints}}, def);
      std::printf("%-14s seed %3llu  length %.4f  deflections %zu\n", sp.name, static_cast<unsigned long long>(seed), r.length, r.waypoints.size() - 2);
      break;
    }
  }
  return 0;
}
