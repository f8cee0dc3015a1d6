#include "autodrone/sweep/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

namespace autodrone::sweep {
namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

// SIGINT and SIGTERM set a flag and interrupt waitpid (no SA_RESTART).
struct InterruptGuard {
  struct sigaction old_int {}, old_term {};
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~InterruptGuard() { sigaction(SIGINT, &old_int, nullptr), sigaction(SIGTERM, &old_term, nullptr); }
};

std::vector<std::string> server_args(const Plan& plan, const RunFiles& f) {
  std::vector<std::string> a{plan.options.server.string(), "--scenario", f.scenario.string(), "--no-dds", "--fast", "--quiet", "--report", f.report.string()};
  if (plan.options.events) a.insert(a.end(), {"--events", f.events.string()});
  if (plan.options.until_done) a.push_back("--until-done");
  return a;
}

// Starts argv[0] with stdin from /dev/null and stdout + stderr into `log`. Returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int in = open("/dev/null", O_RDONLY), out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0) _exit(126);
    dup2(in, 0), dup2(out, 1), dup2(out, 2);
    std::vector<char*> argv;
    for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    signal(SIGINT, SIG_DFL), signal(SIGTERM, SIG_DFL);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "autodrone-sweep: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return std::string("exit ") + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("signal ") + std::to_string(WTERMSIG(status));
  return "exit -1";
}

// Runs a command, capturing stdout and stderr together.
int capture(const std::vector<std::string>& args, std::string& output) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], 1), dup2(fds[1], 2);
    std::vector<char*> argv;
    for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  output.clear();
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    output.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string clock_text(double s) {
  const long t = std::lround(std::max(0.0, s));
  char b[32];
  if (t >= 3600) std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

// The progress bar (a terminal) or a line per finished run (a log).
struct Progress {
  bool on = true, tty = isatty(STDERR_FILENO) != 0;
  std::size_t total = 0, finished = 0, failed = 0;
  Clock::time_point t0 = Clock::now();

  void show(const std::string& extra = "") const {
    if (!on || !tty) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const int width = 30, filled = total ? static_cast<int>(width * finished / total) : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::string left = finished ? std::string("~") + clock_text(elapsed / static_cast<double>(finished) * static_cast<double>(total - finished)) : "?";
    std::fprintf(stderr, "\r[%s] %zu/%zu runs, %zu failed, %s elapsed, %s left%s   ", bar.c_str(), finished, total, failed, clock_text(elapsed).c_str(),
                 left.c_str(), extra.c_str());
  }
  void finished_run(const std::string& name, const RunStatus& s) {
    ++finished;
    failed += s.state == RunState::failed;
    if (!on) return;
    if (tty) return show();
    std::fprintf(stderr, "[%zu/%zu] %s: %s (%s, %.1f s)\n", finished, total, name.c_str(), to_string(s.state), s.exit.c_str(), s.wall_s);
  }
  void end() const {
    if (on && tty) std::fprintf(stderr, "\n");
  }
};

// "0-3,5,7-9" from sorted indices, for sbatch --array.
std::string array_spec(const std::vector<std::size_t>& todo) {
  std::string spec;
  for (std::size_t i = 0; i < todo.size();) {
    std::size_t j = i;
    while (j + 1 < todo.size() && todo[j + 1] == todo[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += std::to_string(todo[i]);
    if (j > i) spec += '-', spec += std::to_string(todo[j]);
    i = j + 1;
  }
  return spec;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

RunStatus run_one(const std::filesystem::path& dir, const Plan& plan, std::size_t index) {
  const RunFiles f = run_files(dir, plan.runs.at(index).name);
  std::error_code ec;
  std::filesystem::remove(f.exit, ec), std::filesystem::remove(f.report, ec);
  const auto t0 = Clock::now();
  const pid_t pid = spawn(server_args(plan, f), f.log);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  write_exit(f, exit_text(status), std::chrono::duration<double>(Clock::now() - t0).count());
  return run_status(dir, plan.runs[index].name);
}

std::vector<std::size_t> runs_to_do(const std::filesystem::path& dir, const Plan& plan, bool resume) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const RunState s = run_status(dir, plan.runs[i].name).state;
    if (!resume || (s != RunState::done && s != RunState::expect_failed)) todo.push_back(i);
  }
  return todo;
}

int run_local(const std::filesystem::path& dir, const Plan& plan, const std::vector<std::size_t>& todo, const LocalDef& def) {
  const int jobs = def.jobs > 0 ? def.jobs : std::max(1u, std::thread::hardware_concurrency());
  InterruptGuard guard;
  Progress progress;
  progress.on = def.progress, progress.total = todo.size();
  struct Running {
    std::size_t index;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int failed = 0;
  progress.show();
  while ((next < todo.size() || !running.empty()) && !g_interrupted) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = todo[next++];
      const RunFiles f = run_files(dir, plan.runs[i].name);
      std::error_code ec;
      std::filesystem::remove(f.exit, ec), std::filesystem::remove(f.report, ec);
      running[spawn(server_args(plan, f), f.log)] = {i, Clock::now()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) continue;  // interrupted: the loop's condition decides
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::string& name = plan.runs[it->second.index].name;
    write_exit(run_files(dir, name), exit_text(status), std::chrono::duration<double>(Clock::now() - it->second.start).count());
    const RunStatus s = run_status(dir, name);
    failed += s.state == RunState::failed;
    progress.finished_run(name, s);
    running.erase(it);
  }
  if (g_interrupted) {
    // The runs cut short stay pending (no exit file): --resume runs them again.
    for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    for (const auto& [pid, r] : running) {
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    }
    progress.end();
    std::fprintf(stderr, "autodrone-sweep: interrupted; %zu runs not finished (--resume runs them)\n", todo.size() - progress.finished);
    return failed + static_cast<int>(todo.size() - progress.finished);
  }
  progress.end();
  return failed;
}

std::string submit_slurm(const std::filesystem::path& dir_in, const Plan& plan, const std::vector<std::size_t>& todo, const SlurmDef& def) {
  const std::filesystem::path dir = std::filesystem::absolute(dir_in).lexically_normal();
  std::filesystem::create_directories(dir / "slurm");
  const std::filesystem::path script = dir / "slurm" / "array.sh";
  {
    std::ofstream out(script, std::ios::trunc);
    out << "#!/bin/sh\n# One run of the sweep a task: the task's array index is the run's index in sweep.json.\n"
        << "exec " << shell_quote(def.sweep_binary.string()) << " task " << shell_quote(dir.string()) << " \"$SLURM_ARRAY_TASK_ID\"\n";
    if (!out.flush()) throw std::runtime_error(script.string() + ": cannot write");
  }
  std::filesystem::permissions(script, std::filesystem::perms::owner_exec, std::filesystem::perm_options::add);
  std::string spec = array_spec(todo);
  if (def.max_parallel > 0) spec += std::string("%") + std::to_string(def.max_parallel);
  std::vector<std::string> args{"sbatch", "--parsable", "--job-name=autodrone-sweep", "--array=" + spec,
                                "--output=" + (dir / "slurm" / "%A_%a.out").string(), "--chdir=" + dir.string()};
  if (!def.partition.empty()) args.push_back("--partition=" + def.partition);
  if (!def.time.empty()) args.push_back("--time=" + def.time);
  args.insert(args.end(), def.sbatch_args.begin(), def.sbatch_args.end());
  args.push_back(script.string());
  std::string out;
  const int rc = capture(args, out);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (rc != 0) throw std::runtime_error(std::string("sbatch failed (exit ") + std::to_string(rc) + "): " + out);
  std::string job = out.substr(out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1);
  job = job.substr(0, job.find(';'));  // "id;cluster" on a federation
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos) throw std::runtime_error("sbatch gave no job id: " + out);
  std::ofstream(dir / "slurm" / "job_id", std::ios::trunc) << job << "\n";
  if (def.wait) wait_slurm(dir, plan, job, def.poll_s, true);
  return job;
}

std::string slurm_queue_state(const std::string& job_id) {
  std::string out;
  if (capture({"squeue", "-h", "-r", "-j", job_id, "-o", "%T"}, out) != 0) return {};  // no longer known: it ended
  std::map<std::string, int> states;
  std::size_t at = 0;
  for (std::size_t nl; (nl = out.find('\n', at)) != std::string::npos || at < out.size(); at = nl + 1) {
    if (nl == std::string::npos) nl = out.size();
    const std::string s = out.substr(at, nl - at);
    if (!s.empty()) ++states[s];
  }
  std::string text;
  for (const auto& [s, n] : states) text += (text.empty() ? "" : ", ") + s + std::string(" ") + std::to_string(n);
  return text;
}

void wait_slurm(const std::filesystem::path& dir, const Plan& plan, const std::string& job_id, double poll_s, bool show) {
  InterruptGuard guard;
  Progress progress;
  progress.on = show, progress.total = plan.runs.size();
  std::vector<bool> seen(plan.runs.size(), false);
  for (;;) {
    const std::string queue = slurm_queue_state(job_id);
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (seen[i]) continue;
      const RunStatus s = run_status(dir, plan.runs[i].name);
      if (s.state != RunState::pending) seen[i] = true, progress.finished_run(plan.runs[i].name, s);
    }
    if (queue.empty()) break;
    progress.show(", job " + job_id + ": " + queue);
    for (double t = 0; t < poll_s && !g_interrupted; t += 0.1) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (g_interrupted) {
      progress.end();
      std::fprintf(stderr, "autodrone-sweep: stopped waiting; job %s goes on (autodrone-sweep status %s)\n", job_id.c_str(), dir.c_str());
      return;
    }
  }
  progress.end();
}

}  // namespace autodrone::sweep
