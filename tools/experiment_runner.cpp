#include "experiment_runner.hpp"

#include "cli_support.hpp"
#include "shm_ports.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "mitl/experiment/run_metrics.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "process_group.hpp"

namespace mitl::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// Installs the SIGINT/SIGTERM handlers for the lifetime of the object and restores the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};


std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// The progress bar on stderr: redrawn in place on a terminal, else a plain line at every tenth
// of the runs and at least every 10 s.
class Progress {
 public:
  Progress(std::size_t total, std::size_t already) : total_(total), already_(already), tty_(::isatty(STDERR_FILENO) != 0) {}

  void update(std::size_t done, std::size_t running, std::size_t failed, bool force = false) {
    const auto now = Clock::now();
    const std::size_t decile = total_ == 0 ? 10 : done * 10 / total_;
    if (tty_) {
      if (!force && now - last_ < std::chrono::milliseconds(100)) return;
    } else if (!force && decile == last_decile_ && now - last_ < std::chrono::seconds(10)) {
      return;
    }
    last_ = now;
    last_decile_ = decile;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t fresh = done - already_;
    const double eta = fresh == 0 ? NAN : elapsed / static_cast<double>(fresh) * static_cast<double>(total_ - done);
    std::ostringstream line;
    const std::size_t width = 24, filled = total_ == 0 ? width : done * width / total_;
    if (tty_) line << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] ";
    else line << "experiment: ";
    line << done << "/" << total_ << " runs (" << (total_ == 0 ? 100 : done * 100 / total_) << "%), " << running
         << " running, " << failed << " failed, elapsed " << clock_text(elapsed) << ", ETA "
         << (done == total_ ? clock_text(0) : clock_text(eta));
    if (!tty_ && line.str() == last_line_) return;  // a plain log repeats nothing
    last_line_ = line.str();
    if (tty_) std::cerr << "\r\033[K" << line.str() << std::flush;
    else std::cerr << line.str() << "\n";
    drawn_ = true;
  }
  /// Ends the redrawn line (a terminal) so that what follows starts on a line of its own.
  void finish() {
    if (tty_ && drawn_) std::cerr << "\n";
  }

 private:
  std::size_t total_, already_;
  bool tty_;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
  std::size_t last_decile_ = static_cast<std::size_t>(-1);
  std::string last_line_;
};

struct Running {
  std::size_t run = 0;
  std::size_t slot = 0;
  Clock::time_point started;
  std::vector<std::string> command;
};

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) fail("cannot write " + tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

ExperimentOutcome run_experiment(const Campaign& c, const std::vector<RunConfig>& runs, const ExperimentOptions& o) {
  ExperimentOutcome out;
  out.results.resize(runs.size());
  const fs::path runs_dir = fs::path(o.out) / "runs";
  std::error_code ec;
  fs::create_directories(runs_dir, ec);
  if (ec) fail("--out: cannot create " + runs_dir.string() + ": " + ec.message());

  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path result = runs_dir / runs[i].id / "result.json";
    if (o.resume && fs::exists(result)) {
      auto r = read_run_result(read_text_file(result), runs[i]);
      if (r) {
        out.results[i] = std::move(r).value();
        ++out.resumed;
        continue;
      }
    }
    pending.push_back(i);
  }

  const bool launch = c.mode == RunMode::Launch;
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, o.jobs));
  std::vector<int> domains;  // one per slot
  if (launch) {
    for (int d = o.domain_base; d <= 232 && domains.size() < jobs; ++d)
      if (!domain_has_port_files(d)) domains.push_back(d);
    if (domains.size() < jobs)
      fail("--domain-base " + std::to_string(o.domain_base) + ": fewer than " + std::to_string(jobs) +
           " free DDS domains up to 232 for the parallel launch runs");
  }
  // Every process of the experiment carries these, so that it can be told apart (tests look).
  ::setenv("MITL_EXPERIMENT_DIR", fs::absolute(o.out).lexically_normal().c_str(), 1);

  StopSignals signals;
  ProcessGroup group;
  std::vector<Running> running;
  std::vector<bool> slot_busy(jobs, false);
  std::size_t next = 0, failed = 0;
  for (const auto& r : out.results)
    if (r && (r->status == RunStatus::Failed || r->status == RunStatus::Timeout)) ++failed;
  Progress progress(runs.size(), out.resumed);
  auto done = [&] { return out.resumed + out.ran; };
  // A launch on hosts has network namespaces to delete, which SIGKILL would leave behind: it is
  // asked first (SIGTERM to the leader alone: it kills its processes and deletes its network),
  // and only what is still there after 5 s is killed. True when the leader has exited.
  auto stop_hosts_run = [&](const std::string& id) {
    if (!launch || c.hosts_path.empty()) return false;
    group.signal(id, SIGCONT);
    group.signal(id, SIGTERM);
    for (int i = 0; i < 1000; ++i) {
      if (group.reap(id)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  };

  auto finish_run = [&](const Running& r, int exit_code, bool timed_out) {
    const RunConfig& run = runs[r.run];
    const fs::path dir = runs_dir / run.id;
    RunResult res;
    res.id = run.id;
    res.config_key = run.config_key;
    res.exit_code = exit_code;
    res.wall_s = std::chrono::duration<double>(Clock::now() - r.started).count();
    res.command = r.command;
    const fs::path trace = dir / "trace.json";
    if (o.measure && !timed_out) {
      o.measure(run, dir.string(), exit_code, res);  // planning runs: their own file, their own status
    } else if (fs::exists(trace) && !timed_out) {
      auto t = read_trace(read_text_file(trace));
      if (t) {
        res.metrics = measure_run(t.value(), run.all_faults());
        res.trace = (fs::path("runs") / run.id / "trace.json").string();
      } else {
        res.error = "trace.json: " + t.error().diagnostics.front().format();
      }
    } else {
      res.error = timed_out ? "timed out after " + std::to_string(o.timeout_s) + " s" : "no trace.json (see output.log)";
    }
    if (!o.measure || timed_out) res.status = timed_out ? RunStatus::Timeout : status_of(exit_code, res.metrics);
    if (res.status == RunStatus::Failed || res.status == RunStatus::Timeout) ++failed;
    write_file_atomically((dir / "result.json").string(), write_run_result(res));
    out.results[r.run] = std::move(res);
    ++out.ran;
  };

  while ((next < pending.size() || !running.empty()) && !g_stop) {
    // Start runs while there are free slots.
    while (next < pending.size() && running.size() < jobs && !g_stop) {
      const RunConfig& run = runs[pending[next++]];
      std::size_t slot = 0;
      while (slot_busy[slot]) ++slot;
      const fs::path dir = runs_dir / run.id;
      fs::remove_all(dir, ec);  // what an interrupted earlier attempt left
      fs::create_directories(dir, ec);
      if (ec) fail("--out: cannot create " + dir.string() + ": " + ec.message());
      std::vector<std::string> argv = {o.mitl};
      for (std::string& a : o.arguments ? o.arguments(run, dir.string()) : run_arguments(c, run, dir.string()))
        argv.push_back(std::move(a));
      if (launch) argv.insert(argv.end(), {"--domain", std::to_string(domains[slot])});
      // Every run on the campaign's hosts (network namespaces that each `mitl launch` makes for
      // itself and deletes afterwards, so parallel runs never share one); network faults are in
      // run_arguments() as --fault like the others.
      if (launch && !c.hosts_path.empty()) argv.insert(argv.end(), {"--hosts", c.hosts_path});
      ::setenv("MITL_EXPERIMENT_RUN", run.id.c_str(), 1);
      group.spawn(run.id, argv, (dir / "output.log").string(), false, true);
      slot_busy[slot] = true;
      running.push_back({run.index, slot, Clock::now(), {argv.begin() + 1, argv.end()}});
    }
    // Reap what ended; kill what ran too long.
    for (std::size_t k = 0; k < running.size();) {
      const Running r = running[k];
      const std::string& id = runs[r.run].id;
      bool ended = group.reap(id);
      bool timed_out = false;
      if (!ended && Clock::now() - r.started > std::chrono::duration<double>(o.timeout_s)) {
        ended = stop_hosts_run(id);
        group.signal_group(id, SIGCONT);
        group.signal_group(id, SIGKILL);
        // SIGKILL cannot be caught: the leader is gone within moments (the others keep running).
        for (int i = 0; i < 1000 && !(ended = group.reap(id)); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        timed_out = true;
      }
      if (!ended) {
        ++k;
        continue;
      }
      // The run's leader is gone; nothing it started may outlive it.
      group.signal_group(id, SIGCONT);
      group.signal_group(id, SIGKILL);
      if (launch && timed_out) remove_stale_port_files(domains[r.slot]);
      finish_run(r, *group.child(id).exit_code, timed_out);
      slot_busy[r.slot] = false;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    progress.update(done(), running.size(), failed);
    if (!running.empty() || next < pending.size()) std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  if (g_stop) {
    out.interrupted = true;
    for (const Running& r : running) (void)stop_hosts_run(runs[r.run].id);
    for (const Running& r : running) {
      const std::string& id = runs[r.run].id;
      group.signal_group(id, SIGCONT);
      group.signal_group(id, SIGKILL);
    }
    group.wait_all(std::chrono::seconds(10));
    if (launch)
      for (const Running& r : running) remove_stale_port_files(domains[r.slot]);
  }
  progress.update(done(), 0, failed, true);
  progress.finish();
  return out;
}

}  // namespace mitl::cli
