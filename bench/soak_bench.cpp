// Soak: the city for 12 simulated hours (its order stream stretched over
// them) on the real server, in fast time with DDS on and a subscriber on the
// events, sampling the server's resident memory and open file descriptors as
// it goes. Prints the figures and writes soak.csv and soak.svg/.png.
//   autodrone-bench-soak [--hours 12] [--out build/bench]
#include "autodrone/dds/dds.hpp"
#include "autodrone/dds/topics.hpp"
#include "autodrone/draw/plot.hpp"
#include "spawn.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace dds = autodrone::dds;
namespace draw = autodrone::draw;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
using autodrone::bench::spawn;
double rss_mb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}
int open_fds(pid_t pid) {
  std::error_code ec;
  int n = 0;
  for (auto it = fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec); !ec && it != fs::directory_iterator(); it.increment(ec)) ++n;
  return n;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Soak: the city for many simulated hours, memory and descriptors sampled"};
  double hours = 12;
  std::string out_dir = "build/bench";
  int domain = 140;
  app.add_option("--hours", hours, "simulated hours")->check(CLI::Range(0.1, 1000.0));
  app.add_option("--out", out_dir, "where soak.csv and soak.svg/.png go");
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 230));
  CLI11_PARSE(app, argc, argv);
  if (!std::getenv("CYCLONEDDS_URI")) setenv("CYCLONEDDS_URI", std::string(dds::loopback_config()).c_str(), 1);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  fs::create_directories(out_dir);
  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  // The city, its order stream over the whole span at a rate its fleet keeps
  // up with (the city's own 250 an hour is a rush: the backlog would grow).
  YAML::Node city = YAML::LoadFile(AUTODRONE_SOURCE_DIR "/scenarios/delivery/city.yaml");
  const double span = hours * 3600;
  const double rate = 150;
  city["order_stream"]["rate_per_hour"] = rate;
  city["name"] = "soak-city";
  city["end_time"] = span;
  city["order_stream"]["count"] = static_cast<int>(rate * hours * 0.97);
  city.remove("expect");
  city["map"]["polygons"].SetStyle(YAML::EmitterStyle::Block);
  const std::string scenario = out_dir + "/soak-city.yaml";
  {
    YAML::Emitter e;
    e << city;
    std::ofstream(scenario) << e.c_str() << "\n";
  }
  const std::string report = out_dir + "/soak-report.json";
  const pid_t server = spawn({(bin / "autodrone-server").string(), "--scenario", scenario, "--domain", std::to_string(domain), "--fast", "--quiet",
                              "--rate", "5", "--report", report},
                             out_dir + "/soak-server.txt");
  const pid_t events = spawn({(bin / "autodrone-echo").string(), "event", "--domain", std::to_string(domain)}, "/dev/null");
  dds::Participant p(static_cast<dds_domainid_t>(domain));
  dds::Topic<autodrone_msg_Status> st(p, autodrone_msg_Status_desc, dds::kStatusTopic);
  dds::Reader<autodrone_msg_Status> status(p, st, dds::qos_for(*dds::find_topic(dds::kStatusTopic)));
  struct Sample { double wall, sim_h, rss_mb; int fds; };
  std::vector<Sample> samples;
  const auto t0 = std::chrono::steady_clock::now();
  double sim = 0;
  bool finished = false;
  int next_print = 1;
  while (!finished) {
    status.wait(500ms);
    status.take([&](const autodrone_msg_Status& s, const dds_sample_info_t&) { sim = s.sim_time, finished = finished || s.finished; });
    int wstatus = 0;
    if (waitpid(server, &wstatus, WNOHANG) == server) break;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    samples.push_back({wall, sim / 3600, rss_mb(server), open_fds(server)});
    if (sim / 3600 >= next_print) {
      std::printf("  t = %5.1f h (wall %6.1f s): %6.1f MB resident, %d file descriptors\n", sim / 3600, wall, samples.back().rss_mb, samples.back().fds);
      ++next_print;
    }
  }
  int wstatus = 0;
  if (waitpid(server, &wstatus, 0) < 0) {}
  kill(events, SIGTERM);
  waitpid(events, nullptr, 0);
  std::ofstream csv(out_dir + "/soak.csv");
  csv << "wall_s,sim_h,rss_mb,fds\n";
  for (const Sample& s : samples) csv << s.wall << "," << s.sim_h << "," << s.rss_mb << "," << s.fds << "\n";
  // Flat: the figures at the first hour against those at the end.
  auto at_hour = [&](double h) {
    for (const Sample& s : samples)
      if (s.sim_h >= h) return s;
    return samples.back();
  };
  const Sample first = at_hour(1), last = samples.back();
  int fd_min = 1 << 30, fd_max = 0;
  double rss_max = 0;
  for (const Sample& s : samples)
    if (s.sim_h >= 1) fd_min = std::min(fd_min, s.fds), fd_max = std::max(fd_max, s.fds), rss_max = std::max(rss_max, s.rss_mb);
  std::printf("soak: %.0f simulated hours in %.0f s; resident memory %.1f MB at 1 h, %.1f MB at %.1f h (max %.1f); file descriptors %d..%d after 1 h\n",
              last.sim_h, last.wall, first.rss_mb, last.rss_mb, last.sim_h, rss_max, fd_min, fd_max);
  {
    std::ifstream in(report);
    const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    if (!r.is_discarded())
      std::printf("soak: %d orders, %d delivered, %d rejected, %d pending at the end; %d collisions, %d losses of separation, %d failures\n",
                  r.value("orders", 0), r.value("delivered", 0), r.value("rejected", 0), r.value("pending", 0), r.value("collisions", 0),
                  r.value("separation_losses", 0), r.value("failures", 0));
  }
  draw::Canvas canvas(800, 560);
  draw::ChartDef mem, fds;
  mem.title = "server resident memory, soak of the city (" + draw::tick_label(hours) + " simulated hours, DDS on)";
  mem.x_label = "simulated hours";
  mem.y_label = "MB";
  fds.x_label = "simulated hours";
  fds.y_label = "open file descriptors";
  draw::Series m{"RSS", draw::palette(0), {}, {}}, f{"descriptors", draw::palette(1), {}, {}};
  for (const Sample& s : samples) m.points.push_back({s.sim_h, s.rss_mb}), f.points.push_back({s.sim_h, static_cast<double>(s.fds)});
  mem.series = {m};
  fds.series = {f};
  mem.references = {{0, "", {200, 200, 200}}};  // the axis from 0
  fds.references = {{0, "", {200, 200, 200}}};
  draw::draw_chart(canvas, mem, 0, 0, 800, 300);
  draw::draw_chart(canvas, fds, 0, 300, 800, 260);
  draw::write_plot(canvas, out_dir + "/soak");
  std::printf("wrote %s/{soak.csv,soak.svg,soak.png,soak-report.json}\n", out_dir.c_str());
  return WIFEXITED(wstatus) && WEXITSTATUS(wstatus) <= 1 ? 0 : 1;
}
