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
#include <sstream>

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

/// The time loop of a started or resumed run, to its end, a failure or a stop.
class TimeLoop {
 public:
  TimeLoop(const CaseDef& def, coupling::Simulation& sim, RunOutput& output, fs::path dir,
           std::uint64_t case_hash, const RunControl& control)
      : def_(def),
        sim_(sim),
        output_(output),
        dir_(std::move(dir)),
        case_hash_(case_hash),
        control_(control),
        start_(Clock::now()) {
    const double interval = def_.output.checkpoint_interval.value_or(0.0);
    next_checkpoint_ = interval > 0.0 ? sim_.time() + interval : kNever;
  }

  int run() {
    install_stop_handlers();
    Progress progress(def_.output.progress, def_.time.end.value(), sim_.steps(), sim_.time());
    try {
      while (sim_.is_ongoing()) {
        const coupling::StepReport r = sim_.advance();
        output_.record(r);
        if (r.retries > 0) {
          progress.end_line();
          std::fprintf(stderr,
                       "gannet: step %ld (t = %.6g s) was retried with dt = %.4g s; it failed at\n",
                       r.step, r.time, r.dt);
          for (const auto& f : r.failures) std::fprintf(stderr, "  %s\n", f.c_str());
        }
        if (!r.coupling_converged) {
          progress.end_line();
          std::fprintf(stderr,
                       "gannet: warning: step %ld (t = %.6g s): the %s coupling did not converge "
                       "in %d iterations (relative interface residual %.3g > tolerance %.3g); "
                       "the step is kept. Raise [coupling] max_iterations or lower [time] dt\n",
                       r.step, r.time, def_.coupling.scheme.c_str(), r.coupling_iterations,
                       r.coupling_residual, def_.coupling.tolerance);
        }
        const bool last = !sim_.is_ongoing();
        if (output_.frame_due(r, last)) output_.write_frame();
        progress.update(r.step, sim_.time(), last);

        if (control_.kill_after_step > 0 && r.step >= control_.kill_after_step) std::raise(SIGKILL);
        if (control_.stop_after_step > 0 && r.step >= control_.stop_after_step)
          request_stop(SIGTERM);
        if (const int signal = stop_requested(); signal != 0 && !last) {
          progress.end_line();
          checkpoint();
          std::fprintf(stderr,
                       "gannet: stopped by %s after step %ld (t = %.6g s); the checkpoint is in "
                       "%s. Go on with: gannet run --resume %s\n",
                       signal == SIGINT ? "SIGINT" : "SIGTERM", sim_.steps(), sim_.time(),
                       checkpoint_folder(dir_).string().c_str(), dir_.string().c_str());
          return signal == SIGINT ? kExitInterrupted : kExitTerminated;
        }
        if (!last && sim_.time() >= next_checkpoint_ - 0.5 * r.dt) {
          checkpoint();
          const double interval = def_.output.checkpoint_interval.value_or(0.0);
          while (next_checkpoint_ <= sim_.time() + 0.5 * r.dt) next_checkpoint_ += interval;
        }
      }
    } catch (const NumericalError& e) {
      output_.write_frame();
      progress.end_line();
      std::fprintf(stderr,
                   "gannet: numerical failure: %s\n"
                   "The last good state (t = %.6g s) is written in %s.\n",
                   e.what(), sim_.time(), dir_.string().c_str());
      print_notes();
      return kExitNumerical;
    }
    // The last checkpoint marks the run complete: a --resume of it has nothing to do.
    checkpoint();
    sim_.finalize();
    return kExitSuccess;
  }

  /// The counts worth a line after the run: the checkpoints' cost, the linear solver's
  /// fallbacks.
  void print_notes() const {
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    if (checkpoints_ > 0)
      std::fprintf(stderr,
                   "gannet: %d checkpoint(s) in %s took %.3g s, %.2g%% of the run's %.3g s\n",
                   checkpoints_, checkpoint_folder(dir_).string().c_str(), checkpoint_seconds_,
                   wall > 0 ? 100.0 * checkpoint_seconds_ / wall : 0.0, wall);
    if (output_.linear_fallbacks() > 0)
      std::fprintf(stderr,
                   "gannet: note: FGMRES handed %ld linear solve(s) to UMFPACK, for the rest of "
                   "their step (its Schur factorization failed, or its scaled residual stayed "
                   "above 1e-9)\n",
                   output_.linear_fallbacks());
  }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  void checkpoint() {
    const auto t0 = Clock::now();
    write_checkpoint(dir_, {case_hash_, sim_.steps(), sim_.time()}, [&](serial::Writer& w) {
      sim_.write_checkpoint(w);
      output_.write_state(w);
    });
    checkpoint_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    ++checkpoints_;
  }

  const CaseDef& def_;
  coupling::Simulation& sim_;
  RunOutput& output_;
  fs::path dir_;
  std::uint64_t case_hash_;
  RunControl control_;
  Clock::time_point start_;
  double next_checkpoint_ = kNever;  ///< the simulated time of the next checkpoint, s
  int checkpoints_ = 0;
  double checkpoint_seconds_ = 0.0;  ///< wall time spent writing checkpoints, s
};

/// After a run that ended well: the render it asks for, and the closing line.
int finish(const CaseDef& def, const coupling::Simulation& sim, const RunOutput& output,
           const TimeLoop& loop, const fs::path& out_dir) {
  if (def.output.render) {
    postproc::RenderOptions ro;
    ro.run_dir = out_dir;
    ro.field = postproc::parse_render_field(def.output.render_field);
    ro.every = static_cast<std::size_t>(def.output.render_every);
    const postproc::RenderResult r = postproc::render_run(ro);
    std::fprintf(stderr, "gannet: rendered %zu frame(s) into %s%s\n", r.frames,
                 (out_dir / "render").string().c_str(),
                 r.animation.empty() ? "" : (", animation " + r.animation.string()).c_str());
  }
  loop.print_notes();
  std::fprintf(
      stderr,
      "gannet: %s done: %ld steps to t = %.6g s, %ld retried at a smaller dt, %zu particles put "
      "back across a wall; results in %s\n",
      def.name.c_str(), sim.steps(), sim.time(), output.retries(), output.penetrations(),
      out_dir.string().c_str());
  return kExitSuccess;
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

}  // namespace

int run_case(const CaseDef& def, const fs::path& out_dir, const RunControl& control) {
  const RunFolderLock lock(out_dir);
  prepare_run_folder(out_dir);
  // The header line first (it marks the folder as a run's), then who ran it and how.
  std::string resolved = resolved_text(def);
  resolved.insert(resolved.find('\n') + 1, provenance_comment(def));
  write_file_atomically(out_dir / "case.resolved.toml", resolved);
  for (const std::string& w : case_warnings(def))
    std::fprintf(stderr, "gannet: warning: %s\n", w.c_str());

  auto sim = build_simulation(def);
  sim->initialize();
  RunOutput output(def, *sim, out_dir);
  output.start();
  TimeLoop loop(def, *sim, output, out_dir, serial::fnv1a(resolved), control);
  const int code = loop.run();
  return code == kExitSuccess ? finish(def, *sim, output, loop, out_dir) : code;
}

int resume_run(const fs::path& run_dir, const RunControl& control) {
  const RunFolderLock lock(run_dir);
  const fs::path case_file = run_dir / "case.resolved.toml";
  if (!is_run_folder(run_dir))
    throw InputError({run_dir.string(), 0}, "",
                     "is not the output folder of a gannet run: it has no case.resolved.toml "
                     "written by gannet",
                     "Give --resume the --out folder of a run that was stopped");
  const std::string resolved = read_file(case_file);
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
  const CaseDef def = resolve_case(read_case_file(case_file, {}));

  auto sim = build_simulation(def);
  sim->initialize();
  RunOutput output(def, *sim, run_dir);
  try {
    serial::Reader in = checkpoint->reader();
    sim->read_checkpoint(in);
    output.resume(in);
    if (in.left() != 0) in.fail("bytes left after the run's state");
  } catch (const serial::FormatError& e) {
    throw InputError({checkpoint->file.string(), 0}, "", e.what(),
                     "Resume with the gannet that wrote it, or run the case again without "
                     "--resume");
  }
  TimeLoop loop(def, *sim, output, run_dir, checkpoint->header.case_hash, control);
  if (!sim->is_ongoing()) {
    std::fprintf(stderr, "gannet: the run in %s is complete (t = %.6g s); nothing to resume\n",
                 run_dir.string().c_str(), sim->time());
    return kExitSuccess;
  }
  std::fprintf(stderr, "gannet: %s resumes at step %ld, t = %.6g s, from %s\n", def.name.c_str(),
               sim->steps(), sim->time(), checkpoint->file.string().c_str());
  const int code = loop.run();
  return code == kExitSuccess ? finish(def, *sim, output, loop, run_dir) : code;
}

}  // namespace gannet::cases