// Planner benchmarks: prints figures, writes CSV and an SVG plot like the
// paper's Fig. 2. Times are wall-clock on this machine, medians of repeats.
//  fig2a  g x g grids with g^2/5 obstacle cells, g = 5..80, bottom-left to top-right
//  fig2b  g = 5..160 with 20 obstacle cells
//  fig2c  80 x 80 with 40..1280 obstacle cells
//  scale  g = 256, 512, 1024 at 20 %: build, warm-up, query median / p95, memory
//  maps   every MovingAI map with its .scen queries
//  update a 3x3 obstacle moving one cell on 1024 x 1024: update vs rebuild
#include "autodrone/draw/plot.hpp"
#include "autodrone/planner/planner.hpp"
#include "autodrone/planner/scen.hpp"

#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace ap = autodrone::planner;
namespace draw = autodrone::draw;
using draw::write_plot;
namespace fs = std::filesystem;

namespace {

double now_us() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// g x g grid with `obstacles` distinct random blocked cells, never the two corner cells.
ap::Grid random_obstacles(int g, int obstacles, std::uint64_t seed) {
  ap::Grid grid(g, g, 1.0);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cell(0, g * g - 1);
  const int limit = std::min(obstacles, g * g - 2);
  int placed = 0;
  while (placed < limit) {
    const int c = cell(rng), x = c % g, y = c / g;
    if ((x == 0 && y == 0) || (x == g - 1 && y == g - 1) || grid.blocked(x, y)) continue;
    grid.set(x, y, true);
    ++placed;
  }
  return grid;
}

struct Timing {
  double build_us = 0, query_us = 0, total_us = 0, length = 0;
  bool found = false;
};

// Medians over `grids` (one seeded map each) and `repeats` runs per map.
Timing time_corner_to_corner(const std::vector<ap::Grid>& grids, ap::Method m, int repeats) {
  std::vector<double> build, query, total;
  Timing t;
  for (const ap::Grid& grid : grids)
    for (int r = 0; r < repeats; ++r) {
      const double t0 = now_us();
      ap::Planner planner(grid, {m});
      const double t1 = now_us();
      const ap::PlanResult res = planner.plan({0, 0}, {grid.width_m(), grid.height_m()});
      const double t2 = now_us();
      build.push_back(t1 - t0);
      query.push_back(t2 - t1);
      total.push_back(t2 - t0);
      if (&grid == &grids.front()) {
        t.found = res.found();
        t.length = res.length;
      }
    }
  t.build_us = median(build);
  t.query_us = median(query);
  t.total_us = median(total);
  return t;
}

struct QueryFigures {
  double build_us = 0, warm_up_us = 0, median_us = 0, p95_us = 0, cold_median_us = 0;
  int not_found = 0;  // queries with no path or an endpoint refused (they are timed too)
  double warm_up_2_us = -1;  // warm_up(2) on a second planner, if asked
};

// The same queries on a fresh planner (caches filling as they go: "cold"),
// then on a second planner after warm_up() built every edge.
QueryFigures measure_queries(const ap::Grid& grid, const std::vector<std::pair<ap::Vec2, ap::Vec2>>& qs, ap::PlannerDef def = {},
                             bool two_threads = false) {
  QueryFigures f;
  const double t0 = now_us();
  ap::Planner cold(grid, def);
  f.build_us = now_us() - t0;
  std::vector<double> cq, q;
  for (auto& [a, b] : qs) {
    const ap::PlanResult r = cold.plan(a, b);
    cq.push_back(r.query_us);
    f.not_found += !r.found();
  }
  ap::Planner planner(grid, def);
  f.warm_up_us = planner.warm_up();
  // Warm queries run in five passes over the list; a query's time is its
  // median pass, so that one preempted run on this shared 2-core VM does not
  // stand for it (a cold pass can only run once: its cache fills).
  constexpr int kPasses = 5;
  std::vector<std::vector<double>> runs(qs.size());
  for (int pass = 0; pass < kPasses; ++pass)
    for (std::size_t i = 0; i < qs.size(); ++i) runs[i].push_back(planner.plan(qs[i].first, qs[i].second).query_us);
  for (auto& r : runs) q.push_back(median(r));
  f.median_us = median(q);
  f.p95_us = pct(q, 0.95);
  if (two_threads) {
    planner = ap::Planner(grid, def);  // the first one's memory goes first: the peak stays one planner's
    f.warm_up_2_us = planner.warm_up(2);
  }
  f.cold_median_us = median(cq);
  return f;
}

// --map FILE [--scen FILE]: the figures of the maps section on a user's map:
// its .scen queries, or 200 seeded random pairs of free cell centres.
// Peers' rules: Polyanya's is no squeeze with endpoints at cell centres
// (squeeze false, corners false); ENLSVG's, the paper's, is the squeeze
// allowed with endpoints on the cells' lattice corners (the .scen's x, y as
// a vertex, y down from the top).
int run_user_map(const std::string& map_path, const std::string& scen_path, const std::string& out_dir, bool squeeze, bool corners) {
  try {
    const ap::Grid grid = ap::Grid::from_movingai(map_path);
    std::vector<std::pair<ap::Vec2, ap::Vec2>> qs;
    if (!scen_path.empty()) {
      const std::vector<ap::ScenQuery> scen = ap::load_scen(scen_path);
      ap::check_scen_matches(scen, grid, scen_path);
      for (const ap::ScenQuery& q : scen) {
        const double p = grid.cell_size();
        if (corners) qs.push_back({ap::Vec2(q.start.x * p, (q.height - q.start.y) * p), ap::Vec2(q.goal.x * p, (q.height - q.goal.y) * p)});
        else qs.push_back(ap::scen_endpoints(q, p));
      }
    } else {
      std::vector<ap::Vec2> free;
      for (int y = 0; y < grid.height(); ++y)
        for (int x = 0; x < grid.width(); ++x)
          if (!grid.blocked(x, y)) free.emplace_back(corners ? ap::Vec2(x, y + 1.0) : ap::Vec2(x + 0.5, y + 0.5));
      if (free.size() < 2) throw ap::MapError(map_path + ": fewer than two free cells");
      std::mt19937_64 rng(7);
      std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
      for (int k = 0; k < 200; ++k) qs.push_back({free[pick(rng)], free[pick(rng)]});
    }
    if (qs.empty()) throw ap::MapError(scen_path + ": no queries");
    const long rss0 = peak_rss_kb();
    const QueryFigures f = measure_queries(grid, qs, {ap::Method::fast, squeeze}, true);
    const long rss = peak_rss_kb() - rss0;
    std::printf("%s (%d x %d, %zu blocked cells), %zu %s queries, fast method, %s, endpoints at cell %s:\n", map_path.c_str(), grid.width(),
                grid.height(), grid.blocked_count(), qs.size(), scen_path.empty() ? "random" : ".scen",
                squeeze ? "squeeze allowed" : "no squeeze", corners ? "corners" : "centres");
    std::printf("  build %.1f ms, warm-up %.1f ms (on two threads: %.1f ms), peak memory +%ld MB\n", f.build_us / 1000, f.warm_up_us / 1000,
                f.warm_up_2_us / 1000, rss / 1024);
    if (f.not_found > 0) std::printf("  %d of %zu queries found no path or had an endpoint refused\n", f.not_found, qs.size());
    std::printf("  cold (a new planner, its caches filling): median %.1f us\n", f.cold_median_us);
    std::printf("  warm (after warm_up): median %.1f us, p95 %.1f us\n", f.median_us, f.p95_us);
    std::ofstream(out_dir + "/map.csv") << "map,queries,build_us,warm_up_us,query_median_us,query_p95_us,cold_query_median_us,peak_rss_kb\n"
                                        << map_path << "," << qs.size() << "," << f.build_us << "," << f.warm_up_us << "," << f.median_us << ","
                                        << f.p95_us << "," << f.cold_median_us << "," << rss << "\n";
    std::printf("wrote %s/map.csv\n", out_dir.c_str());
    return 0;
  } catch (const ap::MapError& e) {
    std::fprintf(stderr, "autodrone-bench-planner: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "autodrone-bench-planner: %s: out of memory\n", map_path.c_str());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone planner benchmarks"};
  std::string out_dir = "build/bench";
  int repeats = 5;
  bool quick = false;
  int fig2_maps = 50;
  app.add_option("--maps", fig2_maps, "seeded maps per point of Fig. 2 (fast method: medians over all)")->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "directory for CSV and SVG");
  app.add_option("--repeats", repeats, "repeats per point (median)")->check(CLI::PositiveNumber);
  app.add_flag("--quick", quick, "smaller runs (for a smoke test)");
  std::string user_map, user_scen;
  app.add_option("--map", user_map, "only this MovingAI map: build, warm-up, memory, cold and warm query medians and p95");
  app.add_option("--scen", user_scen, "with --map: its .scen queries (either form; default: 200 random pairs of free cells)")->needs(app.get_option("--map"));
  bool no_squeeze = false;
  std::string endpoints = "centres";
  app.add_flag("--no-squeeze", no_squeeze, "with --map: forbid passing where obstacles touch only at a corner (Polyanya's rule)")->needs(app.get_option("--map"));
  app.add_option("--endpoints", endpoints, "with --map: queries from cell centres, or from the cells' lattice corners (ENLSVG's and the paper's rule)")
      ->check(CLI::IsMember({"centres", "corners"}))
      ->needs(app.get_option("--map"));
  CLI11_PARSE(app, argc, argv);
  if (quick) fig2_maps = std::min(fig2_maps, 3);
  fs::create_directories(out_dir);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (!user_map.empty()) return run_user_map(user_map, user_scen, out_dir, !no_squeeze, endpoints == "corners");

  std::ofstream fig(out_dir + "/fig2.csv");
  fig << "experiment,g,obstacles,method,build_us,query_us,total_us,length\n";
  // Each panel: milliseconds against its x, the published figures beside ours.
  std::vector<draw::Series> panel_a{{"paper method", draw::rgb("#d62728"), {}, {}},
                                    {"fast method", draw::rgb("#1f77b4"), {}, {}},
                                    {"paper (Jana and Jana, as published)", draw::rgb("#999999"), {}, {}, true}};
  std::vector<draw::Series> panel_b = panel_a, panel_c = panel_a;
  const double paper_a[][2] = {{5, 0.009}, {10, 0.027}, {20, 0.076}, {30, 0.361}, {40, 1.135}, {50, 2.829}, {60, 6.907}, {70, 12.145}, {80, 22.809}};
  const double paper_b[][2] = {{5, 0.061}, {10, 0.024}, {20, 0.039}, {40, 0.032}, {80, 0.037}, {160, 0.043}};
  const double paper_c[][2] = {{40, 0.063}, {80, 0.208}, {160, 0.632}, {320, 2.002}, {640, 6.663}, {1280, 22.809}};
  for (auto& p : paper_a) panel_a[2].points.push_back({p[0], p[1] * 1000});
  for (auto& p : paper_b) panel_b[2].points.push_back({p[0], p[1] * 1000});
  for (auto& p : paper_c) panel_c[2].points.push_back({p[0], p[1] * 1000});

  auto experiment = [&](const char* name, int g, int obstacles, std::vector<draw::Series>& series, double x) {
    // The paper method on the first map; the fast method's medians over
    // `maps` seeded maps (one map can be a lucky or an unlucky draw).
    std::vector<ap::Grid> grids;
    for (int k = 0; k < fig2_maps; ++k)
      grids.push_back(random_obstacles(g, obstacles, 1000 + static_cast<std::uint64_t>(g) * 7 + static_cast<std::uint64_t>(obstacles) + 100003ull * static_cast<std::uint64_t>(k)));
    const Timing paper = time_corner_to_corner({grids.front()}, ap::Method::paper, repeats);
    Timing fast = time_corner_to_corner(grids, ap::Method::fast, repeats);
    const Timing fast_first = time_corner_to_corner({grids.front()}, ap::Method::fast, 1);
    fast.length = fast_first.length;
    fast.found = fast_first.found;
    if (paper.found != fast.found || (paper.found && std::abs(paper.length - fast.length) > 1e-9))
      std::printf("  !! methods disagree on %s g=%d o=%d\n", name, g, obstacles);
    for (auto [t, m] : {std::pair{paper, "paper"}, std::pair{fast, "fast"}})
      fig << name << "," << g << "," << obstacles << "," << m << "," << t.build_us << "," << t.query_us << "," << t.total_us << "," << t.length << "\n";
    series[0].points.push_back({x, paper.total_us / 1000});
    series[1].points.push_back({x, fast.total_us / 1000});
    std::printf("%-6s g=%4d obstacles=%5d  paper %10.3f ms (build %.3f, query %.3f)  fast %8.4f ms (build %.4f, query %.4f)  length %.4f%s\n",
                name, g, obstacles, paper.total_us / 1000, paper.build_us / 1000, paper.query_us / 1000, fast.total_us / 1000,
                fast.build_us / 1000, fast.query_us / 1000, fast.length, fast.found ? "" : " (unreachable)");
  };
  std::printf("fast method: medians over %d seeded maps per point; paper method: the first of them\n", fig2_maps);
  std::printf("== Fig. 2(a): g x g, g^2/5 obstacle cells, corner to corner\n");
  for (int g : {5, 10, 20, 30, 40, 50, 60, 70, 80}) experiment("fig2a", g, g * g / 5, panel_a, g);
  std::printf("== Fig. 2(b): g x g, 20 obstacle cells\n");
  for (int g : {5, 10, 20, 40, 80, 160}) experiment("fig2b", g, 20, panel_b, g);
  std::printf("== Fig. 2(c): 80 x 80, o obstacle cells\n");
  for (int o : {40, 80, 160, 320, 640, 1280}) experiment("fig2c", 80, o, panel_c, o);
  fig.close();
  {
    // The same corner-to-corner query on a planner whose preprocessing is
    // done (Planner::warm_up caches every corner's tangent edges): the
    // counterpart of a query on an already built navigation mesh.
    std::vector<double> warm_q, warm_up_us;
    for (int k = 0; k < fig2_maps; ++k) {
      const ap::Grid grid = random_obstacles(80, 1280, 1000 + 80ull * 7 + 1280ull + 100003ull * static_cast<std::uint64_t>(k));
      ap::Planner planner(grid);
      warm_up_us.push_back(planner.warm_up());
      for (int r = 0; r < repeats; ++r) warm_q.push_back(planner.plan({0, 0}, {80, 80}).query_us);
    }
    std::printf("== 80 x 80, 1280 obstacle cells, corner to corner after warm_up(): query median %.1f us, p95 %.1f us (warm-up median %.1f ms)\n",
                median(warm_q), pct(warm_q, 0.95), median(warm_up_us) / 1000);
    std::ofstream(out_dir + "/fig2_warm.csv") << "g,obstacles,warm_up_median_us,query_median_us,query_p95_us\n"
                                              << "80,1280," << median(warm_up_us) << "," << median(warm_q) << "," << pct(warm_q, 0.95) << "\n";
  }
  {
    draw::Canvas canvas(1200, 340);
    const std::pair<const char*, std::vector<draw::Series>*> panels[] = {
        {"(a) grid size g, g^2/5 obstacles", &panel_a}, {"(b) grid size g, 20 obstacles", &panel_b}, {"(c) obstacles o on 80 x 80", &panel_c}};
    for (int k = 0; k < 3; ++k) {
      draw::ChartDef chart;
      chart.x_label = panels[k].first;
      chart.y_label = "time (ms, log)";
      chart.log_y = true;
      chart.series = *panels[k].second;
      draw::draw_chart(canvas, chart, 400.0 * k, 0, 400, 340);
    }
    write_plot(canvas, out_dir + "/fig2");
  }

  // Scale: random 20 % maps, random queries between free cell centres.
  std::ofstream scale(out_dir + "/scale.csv");
  scale << "g,build_us,warm_up_us,query_median_us,query_p95_us,cold_query_median_us,peak_rss_kb\n";
  std::printf("== scale: g x g at 20 %%, 200 random queries (fast method)\n");
  for (int g : quick ? std::vector<int>{256} : std::vector<int>{256, 512, 1024}) {
    const ap::Grid grid = random_obstacles(g, g * g / 5, 42);
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> c(0, g - 1);
    std::vector<std::pair<ap::Vec2, ap::Vec2>> qs;
    while (qs.size() < 200) {
      int x0 = c(rng), y0 = c(rng), x1 = c(rng), y1 = c(rng);
      if (grid.blocked(x0, y0) || grid.blocked(x1, y1)) continue;
      qs.push_back({{x0 + 0.5, y0 + 0.5}, {x1 + 0.5, y1 + 0.5}});
    }
    const long rss0 = peak_rss_kb();
    const QueryFigures f = measure_queries(grid, qs);
    const long rss = peak_rss_kb() - rss0;
    scale << g << "," << f.build_us << "," << f.warm_up_us << "," << f.median_us << "," << f.p95_us << "," << f.cold_median_us << "," << rss << "\n";
    std::printf("g=%4d  build %8.1f ms  warm-up %8.1f ms  query median %8.1f us  p95 %8.1f us  (cold cache: median %8.1f us)  peak RSS +%ld MB\n",
                g, f.build_us / 1000, f.warm_up_us / 1000, f.median_us, f.p95_us, f.cold_median_us, rss / 1024);
  }

  // MovingAI maps with their .scen queries.
  std::ofstream maps(out_dir + "/maps.csv");
  maps << "map,queries,build_us,warm_up_us,query_median_us,query_p95_us,cold_query_median_us\n";
  std::printf("== MovingAI maps, every .scen query (fast method; 'cold' = before warm-up, caches filling)\n");
  for (const char* name : {"dao/arena.map", "dao/den520d.map", "mazes/maze_000.map", "rooms/16room_000.map",
                           "random20/random512-20-0.map", "starcraft/CatwalkAlley.map"}) {
    const std::string path = std::string(AUTODRONE_MAPS_DIR) + "/" + name;
    const ap::Grid grid = ap::Grid::from_movingai(path);
    std::vector<std::pair<ap::Vec2, ap::Vec2>> qs;
    for (const ap::ScenQuery& q : ap::load_scen(path + ".scen")) qs.push_back(ap::scen_endpoints(q, grid.cell_size()));
    if (quick && qs.size() > 200) qs.resize(200);
    const QueryFigures f = measure_queries(grid, qs);
    maps << name << "," << qs.size() << "," << f.build_us << "," << f.warm_up_us << "," << f.median_us << "," << f.p95_us << "," << f.cold_median_us << "\n";
    std::printf("%-28s %5zu queries  build %7.1f ms  warm-up %8.1f ms  query median %8.1f us  p95 %8.1f us  (cold median %8.1f us)\n", name,
                qs.size(), f.build_us / 1000, f.warm_up_us / 1000, f.median_us, f.p95_us, f.cold_median_us);
  }

  // Changing maps: a 3x3 obstacle moves by one cell.
  {
    const int g = quick ? 256 : 1024;
    ap::Grid grid = random_obstacles(g, g * g / 5, 99);
    ap::Planner planner(grid);
    planner.warm_up();
    std::vector<double> upd;
    for (int k = 0; k < 20; ++k) {
      std::vector<ap::CellChange> ch;
      const int x = 100 + 5 * k, y = 100 + 3 * k;
      for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 4; ++dx) ch.push_back({{x + dx, y + dy}, dx > 0, 1e9});
      upd.push_back(planner.update(ch));
    }
    const double t0 = now_us();
    ap::Planner rebuilt(grid);
    const double rebuild = now_us() - t0;
    const double rewarm = rebuilt.warm_up();
    std::printf("== update on %dx%d: move a 3x3 obstacle one cell: update median %.1f us; rebuild %.1f ms (+ %.1f ms to re-warm): %.0fx faster than rebuild + re-warm\n",
                g, g, median(upd), rebuild / 1000, rewarm / 1000, (rebuild + rewarm) / median(upd));
    std::ofstream(out_dir + "/update.csv") << "g,update_median_us,rebuild_us,rewarm_us\n"
                                           << g << "," << median(upd) << "," << rebuild << "," << rewarm << "\n";
  }
  std::printf("wrote %s/{fig2.csv,fig2.svg,fig2.png,fig2_warm.csv,scale.csv,maps.csv,update.csv}\n", out_dir.c_str());
  return 0;
}
