// Streaming benchmark: the real server streams N drones' DroneState at R Hz
// to one and to three subscriber processes, at real time; the subscribers
// count what arrives (samples per second, loss, latency) and the simulation's
// real-time factor is read from Status meanwhile. In the same run ddsperf
// (cyclonedds-tools) measures the machine's ceiling between two processes.
// Links only the DDS types and wrapper: the server and the city generator
// (autodrone-bench-sim --write-scenario) run as separate processes.
#include "autodrone/draw/plot.hpp"
#include "autodrone/dds/dds.hpp"
#include "autodrone/dds/topics.hpp"
#include "spawn.hpp"

#include <CLI/CLI.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <cstring>
#include <fcntl.h>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace dds = autodrone::dds;
namespace draw = autodrone::draw;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
using autodrone::bench::spawn;
using autodrone::bench::wait_exit;

std::string slurp(const std::string& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Subscriber mode: count DroneState for `seconds` after a 1 s warm-up.
int subscribe(int domain, double seconds, const std::string& result, const std::string& secure) {
  if (!secure.empty()) dds::use_security(secure);
  dds::Participant p(static_cast<dds_domainid_t>(domain));
  dds::Topic<autodrone_msg_DroneState> t(p, autodrone_msg_DroneState_desc, dds::kDroneStateTopic);
  dds::Reader<autodrone_msg_DroneState> r(p, t, dds::qos_for(*dds::find_topic(dds::kDroneStateTopic)));
  std::map<double, long> per_snapshot;
  std::vector<double> latency_us;
  long samples = 0;
  const auto warm = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < warm) {
    r.wait(50ms);
    r.take([](const autodrone_msg_DroneState&, const dds_sample_info_t&) {});
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  while (std::chrono::steady_clock::now() < until) {
    r.wait(20ms);
    const dds_time_t now = dds_time();
    r.take([&](const autodrone_msg_DroneState& s, const dds_sample_info_t& info) {
      ++samples;
      ++per_snapshot[s.sim_time];
      if (samples % 16 == 0) latency_us.push_back(static_cast<double>(now - info.source_timestamp) / 1e3);
    });
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Loss within the snapshots seen whole-window (the first and last may be cut).
  long got = 0, snapshots = 0, most = 0;
  for (auto& [t_sim, n] : per_snapshot) most = std::max(most, n);
  if (per_snapshot.size() > 2) {
    auto b = std::next(per_snapshot.begin()), e = std::prev(per_snapshot.end());
    for (auto it = b; it != e; ++it) { got += it->second; ++snapshots; }
  }
  std::ofstream(result) << nlohmann::json{{"samples", samples}, {"wall_s", wall}, {"snapshots", snapshots}, {"received_in_snapshots", got},
                                          {"drones_per_snapshot", most}, {"latency_p50_us", pct(latency_us, 0.5)},
                                          {"latency_p99_us", pct(latency_us, 0.99)}}
                                .dump()
                        << "\n";
  return 0;
}

struct CaseResult {
  std::string security = "none";  // none, auth (authentication + access control), encrypt (and encryption)
  int drones = 0, subscribers = 0;
  double rate_hz = 0, samples_per_s = 0, loss = 0, latency_p50_us = 0, latency_p99_us = 0, rtf_mean = 0, rtf_min = 0, snapshot_hz = 0;
  long skipped = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone streaming benchmark: DroneState to subscribers over loopback DDS"};
  std::vector<int> counts{1000, 10000};
  std::vector<int> subscriber_counts{1, 3};
  double rate = 10, seconds = 15;
  int domain = 150;
  std::string out_dir = "build/bench", sub_result;
  bool sub_mode = false;
  app.add_option("--drones", counts, "fleet sizes");
  app.add_option("--subscribers", subscriber_counts, "subscriber processes per run");
  app.add_option("--rate", rate, "DroneState rate, Hz")->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "measured seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "first DDS domain to use")->check(CLI::Range(0, 200));
  app.add_option("--out", out_dir, "directory for CSV and SVG");
  app.add_flag("--subscriber-mode", sub_mode, "(internal) run as one counting subscriber");
  app.add_option("--result", sub_result, "(internal) where the subscriber writes its counts");
  std::vector<std::string> security{"none", "auth", "encrypt"};
  std::vector<int> secure_counts{1000, 10000};
  std::string secure_dir;
  app.add_option("--security", security, "DDS Security modes: none, auth (authentication and access control), encrypt (and encryption)")
      ->check(CLI::IsMember({"none", "auth", "encrypt"}));
  app.add_option("--secure-drones", secure_counts, "fleet sizes of the secured runs (one subscriber each)");
  app.add_option("--secure", secure_dir, "(internal) the subscriber's DDS Security set");
  CLI11_PARSE(app, argc, argv);
  if (sub_mode) return subscribe(domain, seconds, sub_result, secure_dir);

  // Everything this benchmark starts stays on loopback: the project's configuration.
  if (!std::getenv("CYCLONEDDS_URI")) setenv("CYCLONEDDS_URI", std::string(dds::loopback_config()).c_str(), 1);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  fs::create_directories(out_dir);
  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  const std::string work = out_dir + "/dds-work";
  fs::create_directories(work);

  // The ceiling: ddsperf between two processes, reliable 64-byte samples.
  double ceiling_ks = 0;
  {
    const std::string d = std::to_string(domain + 50);
    const pid_t pub = spawn({"/usr/bin/ddsperf", "-D", "6", "-i", d, "pub", "size", "64"}, work + "/ddsperf-pub.txt");
    const pid_t sub = spawn({"/usr/bin/ddsperf", "-D", "6", "-i", d, "sub"}, work + "/ddsperf-sub.txt");
    wait_exit(sub);
    wait_exit(pub);
    std::vector<double> rates;
    const std::string out = slurp(work + "/ddsperf-sub.txt");
    const std::regex re("rate ([0-9.]+) kS/s");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it) rates.push_back(std::stod((*it)[1]));
    ceiling_ks = pct(rates, 0.5);
    std::printf("ddsperf ceiling (reliable, 64 B, two processes): %.0f k samples/s (median of %zu seconds)\n", ceiling_ks, rates.size());
  }

  std::vector<CaseResult> results;
  int dom = domain;
  for (const std::string& mode : security) {
  // A development PKI a secured mode (tools/make_pki.sh): the server, and a viewer for every reader here.
  const std::string pki = work + "/pki-" + mode;
  if (mode != "none") {
    if (wait_exit(spawn({"/bin/bash", AUTODRONE_SOURCE_DIR "/tools/make_pki.sh", pki, "--protection", mode == "auth" ? "none" : "encrypt", "--participants",
                         "server viewer"},
                        work + "/pki.txt")) != 0) {
      std::fprintf(stderr, "autodrone-bench-dds: cannot make the PKI: %s\n", slurp(work + "/pki.txt").c_str());
      return 1;
    }
    dds::use_security(pki + "/viewer");
  } else {
    dds::use_security("");
  }
  for (int n : mode == "none" ? counts : secure_counts) {
    const std::string scenario = work + "/city-" + std::to_string(n) + ".yaml";
    if (wait_exit(spawn({(bin / "autodrone-bench-sim").string(), "--drones", std::to_string(n), "--seconds", "3600", "--write-scenario", scenario},
                        work + "/write.txt")) != 0) {
      std::fprintf(stderr, "autodrone-bench-dds: cannot write the scenario: %s\n", slurp(work + "/write.txt").c_str());
      return 1;
    }
    for (int subs : mode == "none" ? subscriber_counts : std::vector<int>{1}) {
      ++dom;
      std::vector<std::string> server_args{(bin / "autodrone-server").string(), "--scenario", scenario, "--domain", std::to_string(dom), "--rate",
                                           std::to_string(rate), "--speed", "1", "--quiet"};
      if (mode != "none") server_args.insert(server_args.end(), {"--secure", pki + "/server"});
      const pid_t server = spawn(server_args, work + "/server.txt");
      // Wait for the server's first Status, then start the subscribers.
      dds::Participant p(static_cast<dds_domainid_t>(dom));
      dds::Topic<autodrone_msg_Status> st(p, autodrone_msg_Status_desc, dds::kStatusTopic);
      dds::Reader<autodrone_msg_Status> status(p, st, dds::qos_for(*dds::find_topic(dds::kStatusTopic)));
      bool up = false;
      for (int k = 0; k < 600 && !up; ++k) {
        status.wait(100ms);
        up = status.take([](const autodrone_msg_Status&, const dds_sample_info_t&) {}) > 0;
      }
      if (!up) {
        kill(server, SIGKILL);
        std::fprintf(stderr, "autodrone-bench-dds: the server did not start: %s\n", slurp(work + "/server.txt").c_str());
        return 1;
      }
      std::vector<pid_t> sub_pids;
      for (int k = 0; k < subs; ++k) {
        std::vector<std::string> sub_args{(bin / "autodrone-bench-dds").string(), "--subscriber-mode", "--domain", std::to_string(dom), "--seconds",
                                          std::to_string(seconds), "--result", work + "/sub" + std::to_string(k) + ".json"};
        if (mode != "none") sub_args.insert(sub_args.end(), {"--secure", pki + "/viewer"});
        sub_pids.push_back(spawn(sub_args, work + "/sub" + std::to_string(k) + ".txt"));
      }
      std::vector<double> rtf;
      std::uint64_t skipped0 = ~0ull, skipped1 = 0;
      double fleet = n;  // the drones the server really has (a base may not fit on the map)
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds + 2);
      while (std::chrono::steady_clock::now() < until) {
        status.wait(200ms);
        status.take([&](const autodrone_msg_Status& s, const dds_sample_info_t&) {
          if (s.sim_time > 5) rtf.push_back(s.real_time_factor);
          fleet = s.drones;
          if (skipped0 == ~0ull) skipped0 = s.state_snapshots_skipped;
          skipped1 = s.state_snapshots_skipped;
        });
      }
      for (pid_t s : sub_pids) wait_exit(s);
      kill(server, SIGTERM);
      wait_exit(server);
      CaseResult r;
      r.security = mode;
      r.drones = n;
      r.subscribers = subs;
      r.rate_hz = rate;
      double samples = 0, wall = 0, got = 0, expected = 0, snapshots = 0;
      std::vector<double> p50, p99;
      for (int k = 0; k < subs; ++k) {
        const nlohmann::json j = nlohmann::json::parse(slurp(work + "/sub" + std::to_string(k) + ".json"), nullptr, false);
        if (j.is_discarded()) {
          std::fprintf(stderr, "autodrone-bench-dds: subscriber %d failed: %s\n", k, slurp(work + "/sub" + std::to_string(k) + ".txt").c_str());
          return 1;
        }
        samples += j["samples"].get<double>();
        wall = std::max(wall, j["wall_s"].get<double>());
        got += j["received_in_snapshots"].get<double>();
        expected += j["snapshots"].get<double>() * fleet;
        snapshots += j["snapshots"].get<double>();
        p50.push_back(j["latency_p50_us"].get<double>());
        p99.push_back(j["latency_p99_us"].get<double>());
      }
      r.samples_per_s = wall > 0 ? samples / wall : 0;
      r.loss = expected > 0 ? 1 - got / expected : 1;
      r.latency_p50_us = pct(p50, 0.5);
      r.latency_p99_us = *std::max_element(p99.begin(), p99.end());
      r.rtf_mean = rtf.empty() ? 0 : std::accumulate(rtf.begin(), rtf.end(), 0.0) / static_cast<double>(rtf.size());
      r.rtf_min = rtf.empty() ? 0 : *std::min_element(rtf.begin(), rtf.end());
      r.snapshot_hz = wall > 0 ? snapshots / subs / wall : 0;
      r.skipped = static_cast<long>(skipped1 - (skipped0 == ~0ull ? 0 : skipped0));
      results.push_back(r);
      std::printf("%-8s %6d drones at %.0f Hz to %d subscriber(s): %8.0f samples/s delivered in all, loss %.3f %%, latency p50 %.0f us p99 %.0f us, "
                  "snapshots %.1f Hz (skipped %ld), real-time factor mean %.2f min %.2f\n",
                  mode == "none" ? "plain" : mode == "auth" ? "auth+ac" : "encrypt", n, rate, subs, r.samples_per_s, 100 * r.loss, r.latency_p50_us,
                  r.latency_p99_us, r.snapshot_hz, r.skipped, r.rtf_mean, r.rtf_min);
    }
  }
  }
  dds::use_security("");
  std::ofstream csv(out_dir + "/dds.csv");
  csv << "security,drones,rate_hz,subscribers,samples_per_s,loss,latency_p50_us,latency_p99_us,snapshot_hz,snapshots_skipped,rtf_mean,rtf_min,ddsperf_ceiling_ks\n";
  for (const CaseResult& r : results)
    csv << r.security << "," << r.drones << "," << r.rate_hz << "," << r.subscribers << "," << r.samples_per_s << "," << r.loss << "," << r.latency_p50_us << ","
        << r.latency_p99_us << "," << r.snapshot_hz << "," << r.skipped << "," << r.rtf_mean << "," << r.rtf_min << "," << ceiling_ks << "\n";
  // Bars: delivered samples/s per case, against the ddsperf ceiling.
  draw::Canvas canvas(820, 340);
  draw::ChartDef chart;
  chart.x_label = "DroneState samples/s delivered (all subscribers), at " + draw::tick_label(rate) + " Hz, sim at real time";
  for (const CaseResult& r : results) {
    char note[64];
    std::snprintf(note, sizeof note, "loss %.2f %%, x%.2f", 100 * r.loss, r.rtf_mean);
    chart.bars.push_back({std::to_string(r.drones) + " x " + std::to_string(r.subscribers) + (r.security == "none" ? "" : " " + r.security), note,
                          r.samples_per_s, draw::palette(r.security == "none" ? 0 : r.security == "auth" ? 1 : 3)});
  }
  chart.references = {{ceiling_ks * 1000, "ddsperf ceiling, reliable 64 B"}};
  draw::draw_chart(canvas, chart, 0, 0, 820, 340);
  draw::write_plot(canvas, out_dir + "/dds");
  std::printf("wrote %s/{dds.csv,dds.svg,dds.png}\n", out_dir.c_str());
  return 0;
}
