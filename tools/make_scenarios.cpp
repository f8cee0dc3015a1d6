// Writes the generated delivery scenarios of scenarios/ (their layouts are too
// large to write by hand): city, disaster (a bird's-eye PNG), moving, towers,
// and one world on each benchmark map. Seeded: the same program writes the
// same files. Run from the repository root: build/bin/autodrone-make-scenarios
#include "autodrone/planner/grid.hpp"

#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ap = autodrone::planner;

namespace {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uni(double a, double b) { return a + (b - a) * static_cast<double>(g() >> 11) * 0x1.0p-53; }
};

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// A 2 km x 2 km city at 2 m: blocks of buildings (boxes and rotated
// rectangles, 10-120 m tall) between streets, 3 bases, 50 drones, 500 orders
// over two hours, cranes and balloons, 3 layers.
void city() {
  Rng r(2026);
  std::ostringstream y;
  y << "# A 2 km x 2 km city at 2 m precision (tools/make_scenarios.cpp): blocks of buildings\n"
    << "# between 20 m streets, three bases, 50 drones, 500 orders over two simulated hours,\n"
    << "# cranes and balloons, three cruise layers. The README's default scenario.\n"
    << "name: city\nseed: 11\nend_time: 10800\nworld: {width: 2000, height: 2000, cell: 2}\nmap:\n  polygons:\n";
  const double block = 100, street = 20;
  int buildings = 0;
  for (double bx = street; bx + block <= 2000; bx += block + street)
    for (double by = street; by + block <= 2000; by += block + street) {
      // Keep the bases' blocks open (parks with a pad).
      const bool park = (bx < 150 && by < 150) || (bx > 1800 && by < 150) || (bx > 900 && bx < 1050 && by > 1800);
      if (park || r.uni(0, 1) < 0.15) continue;
      const int n = 1 + static_cast<int>(r.uni(0, 3.999));
      for (int k = 0; k < n; ++k) {
        const double w = r.uni(20, 45), h = r.uni(20, 45), x = bx + r.uni(0, block - w), yy = by + r.uni(0, block - h);
        const double height = r.uni(0, 1) < 0.1 ? r.uni(80, 150) : r.uni(10, 55);
        if (r.uni(0, 1) < 0.25) {
          // A rotated building: its corners as a polygon.
          const double a = r.uni(0, M_PI / 2), cx = x + w / 2, cy = yy + h / 2, hw = w / 2.6, hh = h / 2.6;
          y << "    - {points: [";
          for (int c = 0; c < 4; ++c) {
            const double sx = (c == 0 || c == 3) ? -hw : hw, sy = c < 2 ? -hh : hh;
            y << (c ? ", " : "") << "[" << num(cx + sx * std::cos(a) - sy * std::sin(a)) << ", " << num(cy + sx * std::sin(a) + sy * std::cos(a)) << "]";
          }
          y << "], height: " << num(height) << "}\n";
        } else {
          y << "    - {box: [" << num(x) << ", " << num(yy) << ", " << num(x + w) << ", " << num(yy + h) << "], height: " << num(height) << "}\n";
        }
        ++buildings;
      }
    }
  y << "bases:\n  - {name: southwest, position: [80, 80], drones: 17}\n  - {name: southeast, position: [1880, 80], drones: 17}\n"
    << "  - {name: north, position: [980, 1900], drones: 16}\n"
    << "drone: {cruise_speed: 12, acceleration: 3, battery_wh: 400, max_payload: 2.5}\n"
    << "perception: {radius: 80, time: 2}\nlayers: [30, 60, 90]\nclearance: 1.5\nmemory: fleet\n"
    << "moving_obstacles:\n"
    << "  - {name: crane-1, size: [4, 30], height: 100, route: [[500, 690], [500, 740]], speed: 1.5}\n"
    << "  - {name: crane-2, size: [30, 4], height: 100, route: [[1230, 1340], [1290, 1340]], speed: 1.5}\n"
    << "  - {name: crane-3, size: [4, 30], height: 70, route: [[1700, 380], [1700, 430]], speed: 1.2}\n"
    << "  - {name: balloon-1, size: [12, 12], height: 200, route: [[300, 1000], [900, 1100], [700, 1500]], speed: 2, loop: true}\n"
    << "  - {name: balloon-2, size: [12, 12], height: 200, route: [[1300, 500], [1600, 900]], speed: 1.8}\n"
    << "order_stream: {count: 500, rate_per_hour: 250, start: 0, payload: [0.2, 2.0], deadline_after: 2700}\n"
    ;
  std::ofstream("scenarios/delivery/city.yaml")
      << y.str() << "expect: {all_settled: true, min_delivered: 480, max_collisions: 0, max_separation_losses: 0, max_failures: 0, min_on_time_rate: 0.9}\n";
  // The same city under timed failures: drones failing in flight, a base
  // closing (its drones go home elsewhere) and opening again, areas closed.
  std::string body = y.str();
  body.replace(body.find("name: city"), 10, "name: stress-failures");
  body.replace(body.find("end_time: 10800"), 15, "end_time: 14400");
  body.replace(0, body.find("name:"),
               "# Stress: the city (see delivery/city.yaml) under timed failures: three drones fail in\n"
               "# flight, the south-east base closes for an hour (its drones in the air go home to the\n"
               "# nearest open base; it launches nothing), and two areas are closed to all flights.\n"
               "# Every order must be delivered or rejected with its reason, nobody hit. Losses of\n"
               "# separation are counted but not yet asserted: one remains in this run (see README).\n");
  // The same city with 200 slowly moving obstacles (cranes swinging over
  // streets, balloons drifting) instead of five.
  {
    std::string m = y.str();
    m.replace(m.find("name: city"), 10, "name: stress-movers-200");
    m.replace(m.find("end_time: 10800"), 15, "end_time: 14400");
    m.replace(0, m.find("name:"),
              "# Stress: the city (see delivery/city.yaml) with 200 slowly moving obstacles: cranes\n"
              "# swinging over the streets and balloons drifting, 0.5-2 m/s, 40-200 m tall.\n"
              "# Every order must be delivered or rejected with its reason. Not yet held, and so not\n"
              "# asserted: 0 collisions. Movers are predicted at constant velocity, and a few that\n"
              "# turn round at the end of their route still hit a drone (see README).\n");
    std::ostringstream movers;
    movers << "moving_obstacles:\n";
    Rng mr(909);
    for (int k = 0; k < 200; ++k) {
      // On a street line (the streets run between the 100 m blocks, every 120 m).
      const bool along_x = k % 2 == 0;
      const double line = 10 + 120 * static_cast<int>(mr.uni(0, 16.99)), a = mr.uni(50, 1900), len = mr.uni(20, 60);
      const double x0 = along_x ? a : line, y0 = along_x ? line : a, x1 = along_x ? a + len : line, y1 = along_x ? line : a + len;
      const bool balloon = k % 5 == 0;
      movers << "  - {name: " << (balloon ? "balloon-" : "crane-") << k << ", size: [" << (balloon ? 8 : 4) << ", " << (balloon ? 8 : 4)
             << "], height: " << num(balloon ? 200 : mr.uni(40, 110)) << ", route: [[" << num(x0) << ", " << num(y0) << "], [" << num(std::min(x1, 1995.0))
             << ", " << num(std::min(y1, 1995.0)) << "]], speed: " << num(mr.uni(0.5, 2.0)) << "}\n";
    }
    const std::size_t from = m.find("moving_obstacles:"), to = m.find("order_stream:");
    m.replace(from, to - from, movers.str());
    std::ofstream("scenarios/stress/movers-200.yaml") << m << "expect: {all_settled: true, min_delivered: 480, max_collisions: 0, max_separation_losses: 0, max_failures: 0, min_real_time_factor: 70, max_memory_mb: 320}\n";
  }
  std::ofstream("scenarios/stress/failures.yaml")
      << body << "events:\n"
      << "  - {time: 900, fail_drone: 3}\n  - {time: 1500, fail_drone: 20}\n  - {time: 2400, fail_drone: 41}\n"
      << "  - {time: 1800, close_base: southeast}\n  - {time: 5400, open_base: southeast}\n"
      << "  - {time: 1200, add_obstacle: {box: [600, 600, 840, 840], height: 1000}}\n"
      << "  - {time: 3600, remove_obstacle: {box: [600, 600, 840, 840]}}\n"
      << "  - {time: 2000, add_obstacle: {box: [1300, 1100, 1420, 1500], height: 1000}}\n"
      << "expect: {all_settled: true, min_delivered: 490, max_collisions: 0, max_separation_losses: 0, max_failures: 0, min_real_time_factor: 200, max_memory_mb: 320}\n";
  std::printf("city: %d buildings\n", buildings);
}

// A rubble field seen from above (dark = obstacle), 600 m x 600 m at 1 m per
// pixel; perception 50 m, so journeys take many stops; new collapses appear.
void disaster() {
  Rng r(77);
  const int W = 600, H = 600;
  std::vector<unsigned char> img(static_cast<std::size_t>(W) * H, 235);
  auto disc = [&](double cx, double cy, double rad, unsigned char v) {
    for (int y = std::max(0, static_cast<int>(cy - rad)); y < std::min(H, static_cast<int>(cy + rad) + 1); ++y)
      for (int x = std::max(0, static_cast<int>(cx - rad)); x < std::min(W, static_cast<int>(cx + rad) + 1); ++x)
        if (std::hypot(x - cx, y - cy) <= rad) img[static_cast<std::size_t>(y) * W + x] = v;
  };
  // Collapsed blocks (large, dark), then scattered rubble (small), then noise
  // (light grey specks that stay free: the threshold sees through them).
  for (int k = 0; k < 45; ++k) disc(r.uni(60, 560), r.uni(40, 540), r.uni(10, 26), static_cast<unsigned char>(r.uni(10, 80)));
  for (int k = 0; k < 700; ++k) disc(r.uni(0, W), r.uni(0, H), r.uni(1, 3.5), static_cast<unsigned char>(r.uni(20, 100)));
  for (int k = 0; k < 3000; ++k) img[static_cast<std::size_t>(r.uni(0, H - 1)) * W + static_cast<std::size_t>(r.uni(0, W - 1))] = 180;
  // The base's landing zone and the survivors' spots stay clear (image rows are top first).
  auto clear = [&](double x, double ym) { disc(x, H - 1 - ym, 8, 235); };
  clear(30, 30);
  const double spots[][2] = {{560, 560}, {540, 120}, {120, 560}, {330, 420}, {450, 300}, {250, 200}, {580, 380}, {380, 580}};
  for (auto& s : spots) clear(s[0], s[1]);
  stbi_write_png("scenarios/delivery/disaster.png", W, H, 1, img.data(), W);
  std::ostringstream y;
  y << "# A rubble field after an earthquake, from a bird's-eye image (disaster.png, dark =\n"
    << "# obstacle, 1 m per pixel; tools/make_scenarios.cpp). Perception reaches only 50 m, so\n"
    << "# each journey takes many stops; new collapses appear while the drones fly.\n"
    << "name: disaster\nseed: 5\nend_time: 7200\nworld: {cell: 1}\nmap:\n  png: disaster.png\n  threshold: 0.5\n  height: 40\n"
    << "bases:\n  - {name: camp, position: [30, 30], drones: 4}\n"
    << "drone: {cruise_speed: 10, acceleration: 3, battery_wh: 300, radius: 0.4}\nclearance: 0.8\n"
    << "perception: {radius: 50, time: 2}\nlayers: [20, 50]\n"
    << "orders:\n";
  int k = 0;
  for (auto& s : spots) {
    y << "  - {id: survivor-" << k + 1 << ", to: [" << s[0] << ", " << s[1] << "], payload: 1.0, release: " << k * 60 << "}\n";
    ++k;
  }
  y << "events:\n"
    << "  - {time: 120, add_obstacle: {box: [300, 330, 330, 345], height: 60}}\n"
    << "  - {time: 400, add_obstacle: {points: [[470, 430], [500, 440], [485, 470]], height: 60}}\n"
    << "  - {time: 700, add_obstacle: {box: [200, 480, 215, 520], height: 60}}\n"
    << "expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0, max_greedy_ratio: 3.0}\n";
  std::ofstream("scenarios/delivery/disaster.yaml") << y.str();
  std::printf("disaster: %zu spots\n", std::size(spots));
}

// Two walls with three gaps each between a base and its customers: the
// shortest paths use the gaps, and slowly moving obstacles cross them.
void moving() {
  std::ostringstream y;
  y << "# Slowly moving obstacles crossing the corridors that the optimal paths use\n"
    << "# (tools/make_scenarios.cpp): two walls with three gaps each, a vehicle or a\n"
    << "# crane sweeping across every gap. Nobody may be hit.\n"
    << "name: moving\nseed: 9\nend_time: 7200\nworld: {width: 600, height: 300, cell: 2}\nmap:\n  polygons:\n";
  for (double wx : {200.0, 400.0}) {
    double last = 0;
    for (double gap : {50.0, 150.0, 250.0}) {
      y << "    - {box: [" << wx << ", " << last << ", " << wx + 10 << ", " << gap - 8 << "], height: 100}\n";
      last = gap + 8;
    }
    y << "    - {box: [" << wx << ", " << last << ", " << wx + 10 << ", 300], height: 100}\n";
  }
  y << "bases:\n  - {name: west, position: [30, 150], drones: 4}\n  - {name: east, position: [570, 150], drones: 2}\n"
    << "drone: {cruise_speed: 12, acceleration: 3, battery_wh: 250}\nperception: {radius: 60, time: 2}\nlayers: [30]\nclearance: 1.5\n"
    << "moving_obstacles:\n";
  int k = 0;
  for (double wx : {200.0, 400.0})
    for (double gap : {50.0, 150.0, 250.0}) {
      const double speed = 1.2 + 0.2 * (k % 5);  // 1.2 .. 2.0 m/s: up to a sixth of cruise speed
      y << "  - {name: sweeper-" << ++k << ", size: [4, 4], height: 100, route: [[" << wx + 20 << ", " << gap - 25 << "], [" << wx + 20 << ", "
        << gap + 25 << "]], speed: " << speed << "}\n";
    }
  y << "  - {name: truck, size: [6, 3], height: 100, route: [[300, 20], [300, 280]], speed: 2.0}\n"
    << "order_stream: {count: 40, rate_per_hour: 60, start: 0, payload: [0.2, 1.5]}\n"
    << "expect: {all_settled: true, min_delivered: 38, max_collisions: 0, max_separation_losses: 0, max_failures: 0}\n";
  std::ofstream("scenarios/delivery/moving.yaml") << y.str();
  std::printf("moving: %d movers\n", k + 1);
}

// Towers of three heights: the layer chosen at each stop decides the way.
void towers() {
  Rng r(31);
  std::ostringstream y;
  y << "# Towers of 40, 90 and 160 m on an 800 m square (tools/make_scenarios.cpp). At each stop\n"
    << "# the drone picks its layer by the paper's heuristic (fewest obstacle cells in the\n"
    << "# window): low where only low towers stand, high over the low ones. The report's\n"
    << "# layer_choices shows the choices.\n"
    << "name: towers\nseed: 4\nend_time: 7200\nworld: {width: 800, height: 800, cell: 2}\nmap:\n  polygons:\n";
  for (int k = 0; k < 90; ++k) {
    const double x = r.uni(60, 740), yy = r.uni(60, 740), s = r.uni(14, 30);
    const double h = k % 3 == 0 ? 160 : k % 3 == 1 ? 90 : 40;
    y << "    - {box: [" << num(x) << ", " << num(yy) << ", " << num(x + s) << ", " << num(yy + s) << "], height: " << h << "}\n";
  }
  y << "bases:\n  - {name: hub, position: [30, 30], drones: 5}\n"
    << "drone: {cruise_speed: 12, acceleration: 3, climb_rate: 3, battery_wh: 300}\nperception: {radius: 80, time: 2}\n"
    << "layers: [30, 60, 120]\nlayer_choice: fewest_cells\nclearance: 1.5\n"
    << "order_stream: {count: 30, rate_per_hour: 60, start: 0, payload: [0.2, 1.5]}\n"
    << "expect: {all_settled: true, min_delivered: 28, max_collisions: 0, max_separation_losses: 0, max_failures: 0}\n";
  std::ofstream("scenarios/delivery/towers.yaml") << y.str();
  std::printf("towers\n");
}

// One delivery world on each benchmark map: a base on a free spot near the
// lower-left corner, orders to random free cells.
void benchmark_maps() {
  struct M {
    const char* file;
    const char* name;
    double cell, radius, clearance;
    int drones, orders;
    int pad;  // the base needs (2 pad + 1)^2 free cells around it
    double perception = 60, battery_wh = 600, end_time = 10800;
    const char* memory = "drone";
  };
  const M maps[] = {
      {"dao/arena.map", "arena", 4, 0.5, 1.0, 3, 12, 2},
      {"dao/den520d.map", "den520d", 2, 0.5, 0.8, 4, 20, 2},
      {"mazes/maze_000.map", "maze_000", 4, 0.4, 0.5, 2, 4, 0, 100, 3000, 43200, "fleet"},
      {"rooms/16room_000.map", "16room_000", 4, 0.4, 0.5, 4, 20, 2},
      {"random20/random512-20-0.map", "random512-20-0", 3, 0.3, 0.3, 3, 10, 1},
      {"starcraft/CatwalkAlley.map", "CatwalkAlley", 2, 0.4, 0.6, 4, 20, 2},
  };
  // What each world must deliver (every order is reachable in these draws)
  // and the greedy ratio it must stay under: the measured figures with some
  // room (README, "Scenarios"), so that a regression of the stop rule fails.
  struct Bound {
    const char* name;
    int min_delivered;
    double max_greedy_ratio;
  };
  const Bound bounds[] = {{"arena", 12, 1.1}, {"den520d", 20, 1.3}, {"maze_000", 4, 2.8}, {"16room_000", 20, 1.8}, {"random512-20-0", 10, 1.1}, {"CatwalkAlley", 20, 2.6}};
  for (const M& m : maps) {
    const Bound* bound = nullptr;
    for (const Bound& b : bounds)
      if (std::string(b.name) == m.name) bound = &b;
    const ap::Grid g = ap::Grid::from_movingai(std::string("scenarios/maps/") + m.file, m.cell);
    // A base where a block of cells is free, nearest the lower-left corner.
    double bx = -1, by = -1, best = 1e300;
    for (int y = m.pad; y < g.height() - m.pad; ++y)
      for (int x = m.pad; x < g.width() - m.pad; ++x) {
        bool free = true;
        for (int dy = -m.pad; dy <= m.pad && free; ++dy)
          for (int dx = -m.pad; dx <= m.pad && free; ++dx) free = !g.blocked(x + dx, y + dy);
        if (free && x + y < best) { best = x + y; bx = (x + 0.5) * m.cell; by = (y + 0.5) * m.cell; }
      }
    std::ostringstream y;
    y << "# A delivery world on the MovingAI benchmark map " << m.file << " (copied into scenarios/maps,\n"
      << "# source in scenarios/maps/SOURCE.md), " << num(m.cell) << " m per cell (tools/make_scenarios.cpp).\n"
      << "# Orders go to random free points: those no drone can reach (a pocket closed\n"
      << "# off, a passage too narrow for the drone and its clearance, beyond the battery)\n"
      << "# are rejected with their reason; every other one is delivered.\n"
      << "name: map-" << m.name << "\nseed: 3\nend_time: " << num(m.end_time) << "\nworld: {cell: " << num(m.cell) << "}\nmap:\n  movingai: ../maps/" << m.file << "\n"
      << "bases:\n  - {name: base, position: [" << num(bx) << ", " << num(by) << "], drones: " << m.drones << "}\n"
      << "drone: {cruise_speed: 10, acceleration: 3, battery_wh: " << num(m.battery_wh) << ", radius: " << num(m.radius) << "}\nclearance: " << num(m.clearance) << "\n"
      << "perception: {radius: " << num(m.perception) << ", time: 2}\nlayers: [30]\nmemory: " << m.memory << "\n"
      << "order_stream: {count: " << m.orders << ", rate_per_hour: 120, start: 0, payload: [0.2, 1.0]}\n"
      << "expect: {all_settled: true, min_delivered: " << bound->min_delivered << ", max_greedy_ratio: " << num(bound->max_greedy_ratio)
      << ", max_collisions: 0, max_separation_losses: 0, max_failures: 0}\n";
    std::ofstream(std::string("scenarios/benchmark-maps/") + m.name + ".yaml") << y.str();
    std::printf("map %s: base at (%.1f, %.1f)\n", m.name, bx, by);
  }
}

}  // namespace

int main() {
  city();
  disaster();
  moving();
  towers();
  benchmark_maps();
  return 0;
}
