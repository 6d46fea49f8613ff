#include "common/jobs.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <optional>
#include <thread>

#include "common/subprocess.hpp"

namespace gannet {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Starts `program args...` with stdin from /dev/null and its output in `log` (replaced, or
/// appended); the child, or nullopt with `error` set.
std::optional<Child> start_child(const std::string& program, const std::vector<std::string>& args,
                                 const fs::path& log, bool append, std::string& error) {
  std::vector<std::string> argv{program};
  argv.insert(argv.end(), args.begin(), args.end());
  SpawnOptions io;
  io.in = Redirect::null();
  io.out = Redirect::file(log, append);
  io.err = Redirect::to_stdout();
  try {
    return spawn(argv, io);
  } catch (const SubprocessError& e) {
    error = fmt::format("{} (log {})", e.what(), log.string());
    return std::nullopt;
  }
}

void set_status(JobResult& r, const ExitStatus& s) {
  r.exit_code = s.exit_code;
  r.signal = s.signal;
}

/// The last few hundred bytes of a file.
std::string tail_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = std::max<std::streamoff>(0, size - 400);
  in.seekg(start);
  std::string text(static_cast<std::size_t>(size - start), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

/// The progress line, refreshed in place on a terminal and printed now and then otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out) : out_(out), tty_(out && ::isatty(::fileno(out)) != 0) {}

  /// A line of its own (a run that finished), above the progress line.
  void message(const std::string& text) {
    if (!out_) return;
    std::fprintf(out_, "%s%s\n", tty_ ? "\r\033[K" : "", text.c_str());
    shown_ = false;
    std::fflush(out_);
  }

  /// Prints text() when forced, or when the last line is old enough.
  void update(const std::function<std::string()>& text, bool force) {
    if (!out_) return;
    const double now = seconds_since(start_);
    if (!force && now - last_ < (tty_ ? 0.5 : 30.0)) return;
    last_ = now;
    std::fprintf(out_, tty_ ? "\r\033[K%s" : "%s\n", text().c_str());
    shown_ = tty_;
    std::fflush(out_);
  }

  void finish() {
    if (out_ && shown_) std::fprintf(out_, "\n");
    shown_ = false;
  }

 private:
  std::FILE* out_;
  bool tty_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now();
  double last_ = -1e9;
};

}  // namespace

std::string JobResult::describe() const {
  if (!error.empty()) return "not started: " + error;
  return ExitStatus{exit_code, signal}.describe();
}

double run_fraction_from_log(const std::string& log_tail) {
  // The runner's progress line: "step N  t = A / B s  ...".
  std::size_t pos = log_tail.rfind("t = ");
  while (pos != std::string::npos) {
    double a = 0.0, b = 0.0;
    if (std::sscanf(log_tail.c_str() + pos, "t = %lf / %lf s", &a, &b) == 2 && b > 0.0)
      return std::clamp(a / b, 0.0, 1.0);
    if (pos == 0) break;
    pos = log_tail.rfind("t = ", pos - 1);
  }
  return 0.0;
}

std::string format_duration(double seconds) {
  if (seconds < 9.95) return fmt::format("{:.1f} s", std::max(0.0, seconds));
  const long s = std::lround(seconds);
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02d} s", s / 60, s % 60);
  return fmt::format("{} h {:02d} min", s / 3600, (s % 3600) / 60);
}

std::vector<JobResult> run_jobs(const std::string& program, const std::vector<Job>& jobs,
                                unsigned parallel, std::FILE* progress, const std::string& label) {
  parallel = std::max(1u, parallel);
  std::vector<JobResult> results(jobs.size());
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return jobs[a].weight > jobs[b].weight; });

  struct Running {
    std::size_t job;
    Child child;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0, done = 0, failed = 0;
  const double total_weight = std::accumulate(jobs.begin(), jobs.end(), 0.0,
                                              [](double s, const Job& j) { return s + j.weight; });
  double done_weight = 0.0;
  const Clock::time_point start = Clock::now();
  ProgressLine line(progress);

  const std::function<std::string()> status_text = [&] {
    double weight = done_weight;
    for (const Running& r : running)
      weight += jobs[r.job].weight * run_fraction_from_log(tail_of(jobs[r.job].log));
    const double elapsed = seconds_since(start);
    const std::string eta = weight > 0.0 && elapsed > 2.0
                                ? format_duration(elapsed * (total_weight - weight) / weight)
                                : std::string("--");
    return fmt::format("{}: {}/{} runs done{}, {} running, {} elapsed, ETA {}", label, done,
                       jobs.size(), failed ? fmt::format(" ({} failed)", failed) : "",
                       running.size(), format_duration(elapsed), eta);
  };

  while (done < jobs.size()) {
    bool launched = false;
    while (running.size() < parallel && next < order.size()) {
      const std::size_t k = order[next++];
      JobResult& r = results[k];
      std::optional<Child> child = start_child(program, jobs[k].args, jobs[k].log, false, r.error);
      if (!child) {
        ++done, ++failed, done_weight += jobs[k].weight;
        line.message(fmt::format("  {}: {}", jobs[k].name, r.describe()));
        continue;
      }
      running.push_back({k, std::move(*child), Clock::now()});
      launched = true;
    }
    if (launched) line.update(status_text, true);
    bool reaped = false;
    for (std::size_t i = 0; i < running.size();) {
      std::optional<ExitStatus> status;
      std::string wait_error;
      try {
        status = running[i].child.poll();
      } catch (const SubprocessError& e) {
        wait_error = fmt::format("waitpid: {}", std::strerror(e.error_number()));
      }
      if (!status && wait_error.empty()) {
        ++i;
        continue;
      }
      const std::size_t k = running[i].job;
      JobResult& r = results[k];
      r.wall_s = seconds_since(running[i].start);
      if (status)
        set_status(r, *status);
      else
        r.error = wait_error;
      ++done, done_weight += jobs[k].weight;
      if (!r.ok()) ++failed;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      line.message(fmt::format("  {}: {} in {} (log {})", jobs[k].name, r.describe(),
                               format_duration(r.wall_s), jobs[k].log.string()));
      reaped = true;
    }
    line.update(status_text, reaped && next >= order.size());
    if (!reaped && done < jobs.size()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  line.finish();
  return results;
}

JobResult run_and_wait(const std::string& program, const std::vector<std::string>& args,
                       const fs::path& log) {
  JobResult r;
  const Clock::time_point start = Clock::now();
  std::optional<Child> child = start_child(program, args, log, true, r.error);
  if (!child) return r;
  try {
    set_status(r, child->wait());
  } catch (const SubprocessError& e) {
    r.error = fmt::format("waitpid: {}", std::strerror(e.error_number()));
  }
  r.wall_s = seconds_since(start);
  return r;
}

}  // namespace gannet
