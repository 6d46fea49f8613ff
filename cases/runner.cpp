#include "cases/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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
#include "cases/scenario.hpp"
#include "common/append_file.hpp"
#include "common/atomic_file.hpp"
#include "common/serial.hpp"
#include "common/stop_signal.hpp"
#include "postproc/fragment_tracker.hpp"
#include "postproc/history.hpp"
#include "postproc/profile.hpp"
#include "postproc/render.hpp"
#include "postproc/vtk_output.hpp"

namespace gannet::cases {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A probe resolved to wall-node indices of the fluid's wall arrays. Its only state is a line
/// probe's next time, which the checkpoints hold; a point or front probe reads the step's
/// loads or mesh afresh at every row.
struct ResolvedProbe {
  const ProbeDef* def;
  std::size_t node = 0;             ///< point and front probe: the wall node nearest `at`
  std::size_t first = 0, last = 0;  ///< the target's nodes [first, last)
  bool closed = false;              ///< the target's last node joins its first
  std::size_t next_time = 0;        ///< line probe: index of the next time to write
};
static_assert(serial::field_count<ResolvedProbe>() == 6,
              "a member of ResolvedProbe that changes during a run must go into "
              "RunOutput::write_state and resume: list it there, then here");

}  // namespace

std::vector<std::string> history_columns(const CaseDef& def, const coupling::Simulation& sim) {
  std::vector<std::string> c{"step",
                             "t",
                             "dt",
                             "particles",
                             "elements",
                             "fragments",
                             "area",
                             "kinetic_energy",
                             "picard_iterations"};
  for (const auto& t : sim.targets())
    for (const auto& r : t->report()) c.push_back(t->name() + "." + r.key);
  for (const auto& p : def.probes)
    if (p.type == "point") {
      c.push_back(p.name + ".p");
    } else if (p.type == "front") {
      c.push_back(p.name + ".x"), c.push_back(p.name + ".y");
    }
  c.push_back("penetrations");
  c.push_back("retries");
  c.push_back("coupling_iterations");
  c.push_back("coupling_residual");
  c.push_back("momentum_x"), c.push_back("momentum_y");
  c.push_back("reference_volume");
  return c;
}

namespace {
/// Creates dir (and its parents); a failure is the environment's.
void make_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_write_error(dir, ec.value());
}

/// Everything a run writes into its output folder (README, "The outputs"). history.csv grows by a
/// row at every step and fragments.csv by the rows of each frame; the rest is written atomically.
class RunOutput {
 public:
  RunOutput(const CaseDef& def, const coupling::Simulation& sim, fs::path dir)
      : def_(def), sim_(sim), dir_(std::move(dir)), history_(history_columns(def, sim)) {
    make_folder(dir_ / "vtk");
    make_folder(dir_ / "profiles");
    resolve_probes();
    next_frame_ = def_.output.vtk_interval;
  }

  /// A new run: the files from their headers, row 0 and frame 0 of the initial state.
  void start() {
    history_file_.create(dir_ / "history.csv", history_.header_line());
    fragments_file_.create(dir_ / "fragments.csv", "t,id,particles,area,cx,cy,vx,vy\n");
    record(coupling::StepReport{});
    write_frame();
  }

  /// Everything the next steps' outputs depend on, into a checkpoint: the files' lengths and
  /// hashes, the frame count and schedule, the .pvd series, the probes' next times, the fragment
  /// tracker and the run's counters. Makes the appended files durable first.
  void write_state(serial::Writer& out) {
    history_file_.sync();
    fragments_file_.sync();
    out("history_size", history_file_.size()), out("history_hash", history_file_.hash());
    out("fragments_size", fragments_file_.size());
    out("fragments_hash", fragments_file_.hash());
    out("frames", frames_), out("next_frame", next_frame_);
    fluid_series_.write_state(out);
    target_series_.write_state(out);
    out("probes", static_cast<std::uint64_t>(probes_.size()));
    for (const ResolvedProbe& p : probes_) out("next_time", p.next_time);
    tracker_.write_state(out);
    out("penetrations", penetrations_), out("retries", retries_);
    out("linear_fallbacks", linear_fallbacks_);
  }

  /// A resumed run: what write_state() wrote. Cuts history.csv and fragments.csv back to their
  /// checkpointed length, and removes the frames and profiles written after it, which the
  /// resumed run writes again.
  void resume(serial::Reader& in) {
    std::uint64_t history_size = 0, history_hash = 0, fragments_size = 0, fragments_hash = 0;
    in("history_size", history_size), in("history_hash", history_hash);
    in("fragments_size", fragments_size), in("fragments_hash", fragments_hash);
    in("frames", frames_), in("next_frame", next_frame_);
    fluid_series_.read_state(in);
    target_series_.read_state(in);
    std::uint64_t probes = 0;
    in("probes", probes);
    if (probes != probes_.size()) in.fail("the probes differ from the case's");
    for (ResolvedProbe& p : probes_) {
      in("next_time", p.next_time);
      if (p.next_time > p.def->times.size()) in.fail("a line probe's next time is out of range");
    }
    tracker_.read_state(in);
    in("penetrations", penetrations_), in("retries", retries_);
    in("linear_fallbacks", linear_fallbacks_);

    history_file_.resume(dir_ / "history.csv", history_size, history_hash);
    fragments_file_.resume(dir_ / "fragments.csv", fragments_size, fragments_hash);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "vtk", ec)) {
      const std::string name = e.path().filename().string();
      const std::size_t digits = name.find_first_of("0123456789");
      if (digits == std::string::npos || !is_gannet_output(fs::path("vtk") / name)) continue;
      if (std::stol(name.substr(digits)) >= frames_) fs::remove(e.path(), ec);
    }
    for (const ResolvedProbe& p : probes_)
      for (std::size_t k = p.next_time; k < p.def->times.size(); ++k)
        fs::remove(dir_ / "profiles" / postproc::profile_file_name(p.def->name, p.def->times[k]),
                   ec);
    if (fluid_series_.size() > 0) fluid_series_.write(dir_ / "fluid.pvd");
    if (target_series_.size() > 0) target_series_.write(dir_ / "targets.pvd");
  }

  /// Appends the history row of the current state; writes due line profiles.
  void record(const coupling::StepReport& r) {
    const auto& fluid = sim_.fluid();
    const double dt = r.dt;
    std::vector<double> row{static_cast<double>(r.step),
                            sim_.time(),
                            dt,
                            static_cast<double>(fluid.particles().size()),
                            static_cast<double>(fluid.mesh().triangles.size()),
                            static_cast<double>(fluid.mesh().fragment_count),
                            fluid.area(),
                            fluid.kinetic_energy(),
                            static_cast<double>(r.fluid.picard_iterations)};
    for (const auto& t : sim_.targets())
      for (const auto& rep : t->report()) row.push_back(rep.value);
    const auto& loads = fluid.wall_loads();
    for (auto& probe : probes_) {
      if (probe.def->type == "point") {
        row.push_back(loads.p[probe.node]);
        continue;
      }
      if (probe.def->type == "front") {
        const Vec2 front = wet_front(probe);
        row.push_back(front.x), row.push_back(front.y);
        continue;
      }
      while (probe.next_time < probe.def->times.size() &&
             sim_.time() >= probe.def->times[probe.next_time] - 0.5 * dt)
        write_profile(probe, probe.def->times[probe.next_time++]);
    }
    row.push_back(static_cast<double>(r.penetrations));
    row.push_back(static_cast<double>(r.retries));
    row.push_back(static_cast<double>(r.coupling_iterations));
    row.push_back(r.coupling_residual);
    const Vec2 momentum = fluid.momentum();
    row.push_back(momentum.x), row.push_back(momentum.y);
    row.push_back(fluid.reference_volume());
    penetrations_ += r.penetrations;
    retries_ += r.retries;
    linear_fallbacks_ += r.fluid.linear_fallbacks;
    history_file_.append(history_.format_row(row));
  }

  /// Whether the step just recorded ends at a frame time: the last step, or a multiple of
  /// output.vtk_interval (to within half the step). Moves the schedule past it.
  bool frame_due(const coupling::StepReport& r, bool last) {
    const double interval = def_.output.vtk_interval;
    const bool due = last || (interval > 0.0 && sim_.time() >= next_frame_ - 0.5 * r.dt);
    if (!due || !(interval > 0.0)) return due;
    const double reached = sim_.time() + 0.5 * r.dt;
    if (next_frame_ + interval > next_frame_ && (reached - next_frame_) / interval < 1e6) {
      while (next_frame_ <= reached) next_frame_ += interval;
    } else {  // an interval under the round-off of the time: the next step's frame
      next_frame_ = reached + interval;
    }
    return true;
  }

  /// Writes a VTK frame, fragments.csv rows and history.csv.
  void write_frame() {
    const auto& fluid = sim_.fluid();
    const auto& P = fluid.particles();
    const auto& mesh = fluid.mesh();
    const auto& walls = fluid.walls();
    const auto& loads = fluid.wall_loads();
    const std::size_t np = P.size(), nw = walls.size();
    std::vector<double> x(P.x), y(P.y), vx(P.vx), vy(P.vy), p(P.p);
    x.insert(x.end(), walls.x.begin(), walls.x.end());
    y.insert(y.end(), walls.y.begin(), walls.y.end());
    vx.insert(vx.end(), walls.vx.begin(), walls.vx.end());
    vy.insert(vy.end(), walls.vy.begin(), walls.vy.end());
    p.insert(p.end(), loads.p.begin(), loads.p.end());
    // The stable ids of fragments.csv, for the .vtu file.
    const std::vector<int> stable = stable_fragment_ids();
    std::vector<std::uint8_t> free(np + nw, 0);
    std::vector<int> fragment(np + nw, -1);
    std::vector<std::int64_t> id(np + nw, -1);
    for (std::size_t i = 0; i < np; ++i) free[i] = (P.flags[i] & fluid::kFreeSurface) != 0;
    for (std::size_t i = 0; i < np && i < mesh.fragment.size(); ++i)
      if (mesh.fragment[i] >= 0) fragment[i] = stable[static_cast<std::size_t>(mesh.fragment[i])];
    for (std::size_t i = 0; i < np; ++i) id[i] = static_cast<std::int64_t>(P.id[i]);
    std::vector<int> triangles;
    triangles.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.insert(triangles.end(), t.begin(), t.end());

    const std::string fluid_file = fmt::format("vtk/fluid_{:06d}.vtu", frames_);
    postproc::write_fluid_vtu(dir_ / fluid_file, {x, y, vx, vy, p, free, fragment, triangles, id});
    fluid_series_.add(sim_.time(), fluid_file);
    fluid_series_.write(dir_ / "fluid.pvd");

    std::vector<postproc::Polyline> lines;
    for (std::size_t k = 0; k < sim_.targets().size(); ++k) {
      const auto& target = *sim_.targets()[k];
      const auto geometry = target.wall();
      const std::size_t b = sim_.wall_offset(k), e = sim_.wall_offset(k + 1);
      lines.push_back({target.name(),
                       geometry.x,
                       geometry.y,
                       geometry.closed,
                       {loads.fx.begin() + b, loads.fx.begin() + e},
                       {loads.fy.begin() + b, loads.fy.begin() + e}});
    }
    if (!lines.empty()) {
      const std::string targets_file = fmt::format("vtk/targets_{:06d}.vtp", frames_);
      postproc::write_polylines_vtp(dir_ / targets_file, lines);
      target_series_.add(sim_.time(), targets_file);
      target_series_.write(dir_ / "targets.pvd");
    }
    append_fragments(stable);
    ++frames_;
  }

  /// Particles put back across a wall so far (penetration recovery).
  std::size_t penetrations() const { return penetrations_; }
  /// Halvings of dt over the run (failed attempts that were retried).
  long retries() const { return retries_; }
  /// Linear solves that FGMRES handed to UMFPACK over the run.
  long linear_fallbacks() const { return linear_fallbacks_; }

 private:
  void resolve_probes() {
    const auto& walls = sim_.fluid().walls();
    for (const auto& probe : def_.probes) {
      std::size_t k = 0;
      while (k < def_.targets.size() && def_.targets[k].name != probe.target) ++k;
      ResolvedProbe r{&probe};
      r.first = sim_.wall_offset(k), r.last = sim_.wall_offset(k + 1);
      r.closed = sim_.targets()[k]->wall().closed;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = r.first; j < r.last; ++j) {
        const double d = std::hypot(walls.x[j] - probe.at.x, walls.y[j] - probe.at.y);
        if (d < best) best = d, r.node = j;
      }
      probes_.push_back(r);
    }
  }

  /// A front probe's position, m: of the unbroken run of wet wall nodes (vertices of the
  /// mesh's triangles) of its target that holds its node, the end farther from that node along
  /// the target (the forward end, towards the target's last node, on a tie); the node itself
  /// when it is dry. On a closed target the run may pass from the last node to the first, and
  /// when the whole outline is wet the front is the node halfway round from its node.
  Vec2 wet_front(const ResolvedProbe& probe) const {
    const auto& fluid = sim_.fluid();
    const auto& walls = fluid.walls();
    const auto& in_element = fluid.mesh().in_element;
    const std::size_t np = fluid.particles().size(), n = probe.last - probe.first;
    auto wet = [&](std::size_t j) { return np + j < in_element.size() && in_element[np + j]; };
    auto at = [&](std::size_t j) { return Vec2{walls.x[j], walls.y[j]}; };
    // The neighbour of node j along the target, forward or backward; j itself at an open end.
    auto neighbour = [&](std::size_t j, bool forward) {
      if (forward) return j + 1 < probe.last ? j + 1 : probe.closed ? probe.first : j;
      return j > probe.first ? j - 1 : probe.closed ? probe.last - 1 : j;
    };
    if (!wet(probe.node)) return at(probe.node);
    std::array<std::size_t, 2> end{probe.node, probe.node};
    std::array<double, 2> along{0.0, 0.0};  // arc length from the node to each end, m
    std::size_t nodes = 1;                  // in the run
    for (const bool forward : {true, false}) {
      std::size_t& j = end[forward ? 0 : 1];
      for (std::size_t k = neighbour(j, forward); k != j && wet(k) && nodes < n;
           k = neighbour(j, forward)) {
        along[forward ? 0 : 1] += norm(at(k) - at(j));
        j = k, ++nodes;
      }
    }
    if (probe.closed && nodes == n && n > 1) {  // wet all round: halfway round, forward
      const double half = 0.5 * (along[0] + along[1] + norm(at(end[1]) - at(end[0])));
      std::size_t j = probe.node;
      for (double s = 0.0; s < half;) {
        const std::size_t k = neighbour(j, true);
        s += norm(at(k) - at(j));
        j = k;
      }
      return at(j);
    }
    return at(along[0] >= along[1] ? end[0] : end[1]);
  }

  void write_profile(const ResolvedProbe& probe, double time) {
    const auto& walls = sim_.fluid().walls();
    const auto& loads = sim_.fluid().wall_loads();
    std::vector<double> s, x, y, p;
    for (std::size_t j = probe.first; j < probe.last; ++j) {
      s.push_back(j == probe.first ? 0.0
                                   : s.back() + std::hypot(walls.x[j] - walls.x[j - 1],
                                                           walls.y[j] - walls.y[j - 1]));
      x.push_back(walls.x[j]), y.push_back(walls.y[j]), p.push_back(loads.p[j]);
    }
    postproc::write_profile_csv(
        dir_ / "profiles" / postproc::profile_file_name(probe.def->name, time), s, x, y, p);
  }

  /// The stable id of each fragment of the current mesh (FragmentTracker).
  std::vector<int> stable_fragment_ids() {
    const auto& P = sim_.fluid().particles();
    const auto& mesh = sim_.fluid().mesh();
    std::vector<int> fragment(P.size(), -1);
    std::copy_n(mesh.fragment.begin(), std::min(P.size(), mesh.fragment.size()), fragment.begin());
    return tracker_.update(P.id, fragment, mesh.fragment_count);
  }

  /// Fragment statistics of the current state: t,id,particles,area,cx,cy,vx,vy, with the stable
  /// ids of stable_fragment_ids().
  void append_fragments(const std::vector<int>& stable) {
    const auto& fluid = sim_.fluid();
    const auto& P = fluid.particles();
    const auto& mesh = fluid.mesh();
    const std::size_t nf = static_cast<std::size_t>(mesh.fragment_count);
    std::vector<double> count(nf, 0), area(nf, 0), cx(nf, 0), cy(nf, 0), vx(nf, 0), vy(nf, 0);
    for (std::size_t i = 0; i < P.size() && i < mesh.fragment.size(); ++i) {
      const int f = mesh.fragment[i];
      if (f < 0) continue;
      count[f] += 1, vx[f] += P.vx[i], vy[f] += P.vy[i];
    }
    const auto& walls = fluid.walls();
    auto X = [&](int n) {
      return mesh.is_wall(n) ? Vec2{walls.x[n - P.size()], walls.y[n - P.size()]}
                             : Vec2{P.x[n], P.y[n]};
    };
    for (const auto& t : mesh.triangles) {
      int f = -1;
      for (int n : t)
        if (!mesh.is_wall(n)) f = mesh.fragment[n];
      const Vec2 a = X(t[0]), b = X(t[1]), c = X(t[2]);
      const double A = fluid::signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
      area[f] += A, cx[f] += A * (a.x + b.x + c.x) / 3.0, cy[f] += A * (a.y + b.y + c.y) / 3.0;
    }
    std::string rows;
    for (std::size_t f = 0; f < nf; ++f)
      rows +=
          fmt::format("{},{},{},{},{},{},{},{}\n", sim_.time(), stable[f], count[f], area[f],
                      area[f] > 0 ? cx[f] / area[f] : 0.0, area[f] > 0 ? cy[f] / area[f] : 0.0,
                      count[f] > 0 ? vx[f] / count[f] : 0.0, count[f] > 0 ? vy[f] / count[f] : 0.0);
    fragments_file_.append(rows);
  }

  const CaseDef& def_;
  const coupling::Simulation& sim_;
  fs::path dir_;
  postproc::History history_;  ///< the columns; the rows go to history_file_
  AppendFile history_file_, fragments_file_;
  postproc::PvdSeries fluid_series_, target_series_;
  std::vector<ResolvedProbe> probes_;
  postproc::FragmentTracker tracker_;
  int frames_ = 0;
  double next_frame_ = 0.0;       ///< the time of the next VTK frame, s
  std::size_t penetrations_ = 0;  ///< particles put back across a wall, whole run
  long retries_ = 0;              ///< halvings of dt, whole run
  long linear_fallbacks_ = 0;     ///< FGMRES solves handed to UMFPACK, whole run
};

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
