// run_case and resume_run (runner.hpp): a run's time loop, its progress line and checkpoints,
// and what it prints when it ends. What the run writes into its folder is RunOutput
// (run_output.cpp).

#include "cases/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "cases/case_checks.hpp"
#include "cases/case_reader.hpp"
#include "cases/checkpoint.hpp"
#include "cases/run_folder.hpp"
#include "cases/run_output.hpp"
#include "cases/scenario.hpp"
#include "common/atomic_file.hpp"
#include "common/serial.hpp"
#include "common/stop_signal.hpp"
#include "postproc/render.hpp"

namespace gannet::cases {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The progress line: steps, simulated time, time per step, ETA. A resumed run counts its
/// speed from where it resumed.
class Progress {
 public:
  Progress(bool enabled, double end_time, long first_step, double first_time)
      : enabled_(enabled),
        end_(end_time),
        first_step_(first_step),
        first_time_(first_time),
        tty_(::isatty(2) != 0) {}
  void update(long step, double t, bool last) {
    if (!enabled_) return;
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!last && wall - printed_ < (tty_ ? 0.25 : 5.0)) return;
    printed_ = wall;
    const double done = t - first_time_;
    const double eta = done > 0 ? std::max(0.0, wall * (end_ - t) / done) : 0.0;
    const std::string eta_text =
        std::isfinite(eta) && eta < 1e9 ? fmt::format("{:6.1f} s", eta) : std::string("     ? s");
    std::fprintf(stderr, "%sstep %6ld  t = %.4e / %.4e s  %7.2f ms/step  ETA %s%s",
                 tty_ ? "\r" : "", step, t, end_,
                 1e3 * wall / static_cast<double>(std::max(step - first_step_, 1L)),
                 eta_text.c_str(), tty_ && !last ? "" : "\n");
    std::fflush(stderr);
    open_line_ = tty_ && !last;
  }
  /// Ends a progress line left open on a terminal, so that a message can follow.
  void end_line() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }

 private:
  bool enabled_;
  double end_;
  long first_step_;
  double first_time_;
  bool tty_;
  Clock::time_point start_ = Clock::now();
  double printed_ = -1e9;
  bool open_line_ = false;  ///< a progress line without its newline is on the terminal
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// After a run that ended well: the render it asks for.
void render(const CaseDef& def, const fs::path& out_dir) {
  if (!def.output.render || out_dir.empty()) return;
  postproc::RenderOptions ro;
  ro.run_dir = out_dir;
  ro.field = postproc::parse_render_field(def.output.render_field);
  ro.every = static_cast<std::size_t>(def.output.render_every);
  const postproc::RenderResult r = postproc::render_run(ro);
  std::fprintf(stderr, "gannet: rendered %zu frame(s) into %s%s\n", r.frames,
               (out_dir / "render").string().c_str(),
               r.animation.empty() ? "" : (", animation " + r.animation.string()).c_str());
}

/// The case as case.resolved.toml holds it; an internal error unless it reads back as itself.
std::string resolved_text(const CaseDef& def) {
  const std::string text = to_toml(def);
  std::string again;
  try {
    again = to_toml(resolve_case(read_case_string(text, "case.resolved.toml", {})));
  } catch (const InputError& e) {
    throw std::logic_error(fmt::format("case.resolved.toml does not read back: {}", e.what()));
  }
  // The first line names where the case was read from; the rest must be the same.
  auto body = [](const std::string& t) { return t.substr(t.find('\n')); };
  if (body(again) != body(text))
    throw std::logic_error("case.resolved.toml reads back as another case");
  return text;
}

/// The comment of case.resolved.toml that names the targets its case file does not hold.
constexpr std::string_view kExtraTargets = "# Targets added by the program that ran it: ";

}  // namespace

/// The state of a started or resumed run, and its time loop.
struct Run::Impl {
  CaseDef def;
  fs::path dir;  ///< empty: nothing is written
  std::optional<RunFolderLock> lock;
  std::unique_ptr<coupling::Simulation> sim;
  std::unique_ptr<RunOutput> output;
  std::uint64_t case_hash = 0;
  RunControl control;
  bool show_progress = true;
  Clock::time_point start = Clock::now();
  std::optional<Progress> progress;
  double next_checkpoint = kNever;  ///< the simulated time of the next checkpoint, s
  int checkpoints = 0;
  double checkpoint_seconds = 0.0;  ///< wall time spent writing checkpoints, s

  static constexpr double kNever = std::numeric_limits<double>::infinity();

  /// The loop's clock, progress line and checkpoint schedule, from the simulation's state.
  void start_loop() {
    start = Clock::now();
    const double interval = dir.empty() ? 0.0 : def.output.checkpoint_interval.value_or(0.0);
    next_checkpoint = interval > 0.0 ? sim->time() + interval : kNever;
    progress.emplace(show_progress && def.output.progress, def.time.end.value(), sim->steps(),
                     sim->time());
  }

  /// One step and its outputs. Returns the exit code of a stop, or 0 to go on.
  int advance_once(coupling::StepReport& r) {
    r = sim->advance();
    output->record(r);
    if (r.retries > 0) {
      progress->end_line();
      std::fprintf(stderr,
                   "gannet: step %ld (t = %.6g s) was retried with dt = %.4g s; it failed at\n",
                   r.step, r.time, r.dt);
      for (const auto& f : r.failures) std::fprintf(stderr, "  %s\n", f.c_str());
    }
    if (!r.coupling_converged) {
      progress->end_line();
      std::fprintf(stderr,
                   "gannet: warning: step %ld (t = %.6g s): the %s coupling did not converge "
                   "in %d iterations (relative interface residual %.3g > tolerance %.3g); "
                   "the step is kept. Raise [coupling] max_iterations or lower [time] dt\n",
                   r.step, r.time, def.coupling.scheme.c_str(), r.coupling_iterations,
                   r.coupling_residual, def.coupling.tolerance);
    }
    const bool last = !sim->is_ongoing();
    if (output->frame_due(r, last)) output->write_frame();
    progress->update(r.step, sim->time(), last);

    if (control.kill_after_step > 0 && r.step >= control.kill_after_step) std::raise(SIGKILL);
    if (control.stop_after_step > 0 && r.step >= control.stop_after_step) request_stop(SIGTERM);
    if (const int signal = stop_requested(); signal != 0 && !last && !dir.empty()) {
      progress->end_line();
      checkpoint();
      std::fprintf(stderr,
                   "gannet: stopped by %s after step %ld (t = %.6g s); the checkpoint is in "
                   "%s. Go on with: gannet run --resume %s\n",
                   signal == SIGINT ? "SIGINT" : "SIGTERM", sim->steps(), sim->time(),
                   checkpoint_folder(dir).string().c_str(), dir.string().c_str());
      return signal == SIGINT ? kExitInterrupted : kExitTerminated;
    }
    if (!last && sim->time() >= next_checkpoint - 0.5 * r.dt) {
      checkpoint();
      const double interval = def.output.checkpoint_interval.value_or(0.0);
      while (next_checkpoint <= sim->time() + 0.5 * r.dt) next_checkpoint += interval;
    }
    if (last) end();
    return 0;
  }

  /// A numerical failure: the last good state, written, and what happened.
  void fail(const NumericalError& e) {
    output->write_frame();
    progress->end_line();
    std::fprintf(stderr,
                 "gannet: numerical failure: %s\n"
                 "The last good state (t = %.6g s) is written in %s.\n",
                 e.what(), sim->time(), dir.empty() ? "memory" : dir.string().c_str());
    print_notes();
  }

  /// The end of a run that reached its end time. The last checkpoint marks the run complete: a
  /// --resume of it has nothing to do.
  void end() {
    if (!dir.empty()) checkpoint();
    sim->finalize();
    render(def, dir);
    print_notes();
    std::fprintf(stderr,
                 "gannet: %s done: %ld steps to t = %.6g s, %ld retried at a smaller dt, %zu "
                 "particles put back across a wall; results in %s\n",
                 def.name.c_str(), sim->steps(), sim->time(), output->retries(),
                 output->penetrations(), dir.empty() ? "memory" : dir.string().c_str());
  }

  /// The counts worth a line after the run: the checkpoints' cost, the linear solver's
  /// fallbacks.
  void print_notes() const {
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (checkpoints > 0)
      std::fprintf(stderr,
                   "gannet: %d checkpoint(s) in %s took %.3g s, %.2g%% of the run's %.3g s\n",
                   checkpoints, checkpoint_folder(dir).string().c_str(), checkpoint_seconds,
                   wall > 0 ? 100.0 * checkpoint_seconds / wall : 0.0, wall);
    if (output->linear_fallbacks() > 0)
      std::fprintf(stderr,
                   "gannet: note: FGMRES handed %ld linear solve(s) to UMFPACK, for the rest of "
                   "their step (its Schur factorization failed, or its scaled residual stayed "
                   "above 1e-9)\n",
                   output->linear_fallbacks());
  }

  void checkpoint() {
    const auto t0 = Clock::now();
    write_checkpoint(dir, {case_hash, sim->steps(), sim->time()}, [&](serial::Writer& w) {
      sim->write_checkpoint(w);
      output->write_state(w);
    });
    checkpoint_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++checkpoints;
  }
};

Run::Run(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Run::Run(const CaseDef& def, Options options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.def = def;
  m.dir = options.out_dir;
  m.control = options.control;
  m.show_progress = options.progress;
  std::string resolved;
  if (!m.dir.empty()) {
    m.lock.emplace(m.dir);
    prepare_run_folder(m.dir);
    // The header line first (it marks the folder as a run's), then who ran it and how.
    resolved = resolved_text(def);
    std::string comments = provenance_comment(def);
    if (!options.extra_targets.empty()) {
      std::string names;
      for (const auto& t : options.extra_targets) names += (names.empty() ? "" : ", ") + t->name();
      comments += std::string(kExtraTargets) + names + "\n";
    }
    resolved.insert(resolved.find('\n') + 1, comments);
    write_file_atomically(m.dir / "case.resolved.toml", resolved);
  }
  for (const std::string& w : case_warnings(def))
    std::fprintf(stderr, "gannet: warning: %s\n", w.c_str());

  m.sim = build_simulation(def, std::move(options.extra_targets));
  m.sim->initialize();
  m.output = std::make_unique<RunOutput>(m.def, *m.sim, m.dir);
  m.output->keep_rows(options.keep_history);
  m.output->start();
  m.case_hash = serial::fnv1a(resolved);
  m.start_loop();
}

std::unique_ptr<Run> Run::resume(const fs::path& run_dir, const RunControl& control) {
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.dir = run_dir;
  m.control = control;
  m.lock.emplace(run_dir);
  const fs::path case_file = run_dir / "case.resolved.toml";
  if (!is_run_folder(run_dir))
    throw InputError({run_dir.string(), 0}, "",
                     "is not the output folder of a gannet run: it has no case.resolved.toml "
                     "written by gannet",
                     "Give --resume the --out folder of a run that was stopped");
  const std::string resolved = read_file(case_file);
  if (resolved.find(kExtraTargets) != std::string::npos)
    throw InputError({case_file.string(), 0}, "",
                     "names targets that its program added and the case file does not hold (a "
                     "Python target): gannet run cannot build them",
                     "Run it again from the program that added them");
  const std::optional<LoadedCheckpoint> checkpoint = load_newest_checkpoint(run_dir);
  if (!checkpoint)
    throw InputError({run_dir.string(), 0}, "",
                     fmt::format("has no checkpoint to resume from in {}: the run stopped before "
                                 "its first one",
                                 checkpoint_folder(run_dir).string()),
                     fmt::format("Run it again from the start: gannet run {} --out {}",
                                 case_file.string(), run_dir.string()));
  if (checkpoint->header.case_hash != serial::fnv1a(resolved))
    throw InputError({case_file.string(), 0}, "",
                     "has changed since the checkpoint was written: the run would not go on as "
                     "it started",
                     "Put back the case.resolved.toml the run wrote, or run the changed case "
                     "from the start into another folder");
  m.def = resolve_case(read_case_file(case_file, {}));

  m.sim = build_simulation(m.def);
  m.sim->initialize();
  m.output = std::make_unique<RunOutput>(m.def, *m.sim, run_dir);
  try {
    serial::Reader in = checkpoint->reader();
    m.sim->read_checkpoint(in);
    m.output->resume(in);
    if (in.left() != 0) in.fail("bytes left after the run's state");
  } catch (const serial::FormatError& e) {
    throw InputError({checkpoint->file.string(), 0}, "", e.what(),
                     "Resume with the gannet that wrote it, or run the case again without "
                     "--resume");
  }
  m.case_hash = checkpoint->header.case_hash;
  m.start_loop();
  if (m.sim->is_ongoing())
    std::fprintf(stderr, "gannet: %s resumes at step %ld, t = %.6g s, from %s\n",
                 m.def.name.c_str(), m.sim->steps(), m.sim->time(),
                 checkpoint->file.string().c_str());
  return std::unique_ptr<Run>(new Run(std::move(impl)));
}

Run::~Run() = default;

bool Run::ongoing() const {
  return impl_->sim->is_ongoing();
}

coupling::StepReport Run::step() {
  if (!ongoing()) throw std::logic_error("Run::step: the run has reached its end time");
  coupling::StepReport r;
  try {
    impl_->advance_once(r);
  } catch (const NumericalError& e) {
    impl_->fail(e);
    throw;
  }
  return r;
}

int Run::run() {
  Impl& m = *impl_;
  if (!m.sim->is_ongoing()) {
    std::fprintf(stderr, "gannet: the run in %s is complete (t = %.6g s); nothing to resume\n",
                 m.dir.string().c_str(), m.sim->time());
    return kExitSuccess;
  }
  install_stop_handlers();
  try {
    coupling::StepReport r;
    while (m.sim->is_ongoing())
      if (const int code = m.advance_once(r); code != 0) return code;
  } catch (const NumericalError& e) {
    m.fail(e);
    return kExitNumerical;
  }
  return kExitSuccess;
}

const CaseDef& Run::def() const {
  return impl_->def;
}
const coupling::Simulation& Run::simulation() const {
  return *impl_->sim;
}
const postproc::History& Run::history() const {
  return impl_->output->rows();
}

int run_case(const CaseDef& def, const fs::path& out_dir, const RunControl& control) {
  Run::Options options;
  options.out_dir = out_dir;
  options.control = control;
  return Run(def, std::move(options)).run();
}

int resume_run(const fs::path& run_dir, const RunControl& control) {
  return Run::resume(run_dir, control)->run();
}

}  // namespace gannet::cases
