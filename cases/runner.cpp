#include "cases/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "common/atomic_file.hpp"
#include "postproc/fragment_tracker.hpp"
#include "postproc/history.hpp"
#include "postproc/profile.hpp"
#include "postproc/render.hpp"
#include "postproc/vtk_output.hpp"

namespace gannet::cases {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A probe resolved to wall-node indices of the fluid's wall arrays.
struct ResolvedProbe {
  const ProbeDef* def;
  std::size_t node = 0;             ///< point probe: the wall node nearest `at`
  std::size_t first = 0, last = 0;  ///< line probe: the target's nodes [first, last)
  std::size_t next_time = 0;        ///< line probe: index of the next time to write
};

/// Everything a run writes into its output folder (README, "The outputs").
class RunOutput {
 public:
  RunOutput(const CaseDef& def, const coupling::Simulation& sim, fs::path dir)
      : def_(def), sim_(sim), dir_(std::move(dir)), history_(history_columns()) {
    fs::create_directories(dir_ / "vtk");
    fs::create_directories(dir_ / "profiles");
    resolve_probes();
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
    history_.add_row(row);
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
    // The stable ids of fragments.csv, once per frame, for the .vtu file and the csv alike.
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
    history_.write(dir_ / "history.csv");
    ++frames_;
  }

  /// Particles put back across a wall so far (penetration recovery).
  std::size_t penetrations() const { return penetrations_; }
  /// Halvings of dt over the run (failed attempts that were retried).
  long retries() const { return retries_; }

 private:
  std::vector<std::string> history_columns() const {
    std::vector<std::string> c{"step",
                               "t",
                               "dt",
                               "particles",
                               "elements",
                               "fragments",
                               "area",
                               "kinetic_energy",
                               "picard_iterations"};
    for (const auto& t : sim_.targets())
      for (const auto& r : t->report()) c.push_back(t->name() + "." + r.key);
    for (const auto& p : def_.probes)
      if (p.type == "point") c.push_back(p.name + ".p");
    c.push_back("penetrations");
    c.push_back("retries");
    c.push_back("coupling_iterations");
    c.push_back("coupling_residual");
    c.push_back("momentum_x"), c.push_back("momentum_y");
    c.push_back("reference_volume");
    return c;
  }

  void resolve_probes() {
    const auto& walls = sim_.fluid().walls();
    for (const auto& probe : def_.probes) {
      std::size_t k = 0;
      while (k < def_.targets.size() && def_.targets[k].name != probe.target) ++k;
      ResolvedProbe r{&probe};
      r.first = sim_.wall_offset(k), r.last = sim_.wall_offset(k + 1);
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = r.first; j < r.last; ++j) {
        const double d = std::hypot(walls.x[j] - probe.at.x, walls.y[j] - probe.at.y);
        if (d < best) best = d, r.node = j;
      }
      probes_.push_back(r);
    }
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

  /// The stable id of each fragment of the current mesh (FragmentTracker); once per frame.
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
    for (std::size_t f = 0; f < nf; ++f)
      fragments_ +=
          fmt::format("{},{},{},{},{},{},{},{}\n", sim_.time(), stable[f], count[f], area[f],
                      area[f] > 0 ? cx[f] / area[f] : 0.0, area[f] > 0 ? cy[f] / area[f] : 0.0,
                      count[f] > 0 ? vx[f] / count[f] : 0.0, count[f] > 0 ? vy[f] / count[f] : 0.0);
    write_file_atomically(dir_ / "fragments.csv", "t,id,particles,area,cx,cy,vx,vy\n" + fragments_);
  }

  const CaseDef& def_;
  const coupling::Simulation& sim_;
  fs::path dir_;
  postproc::History history_;
  postproc::PvdSeries fluid_series_, target_series_;
  std::vector<ResolvedProbe> probes_;
  std::string fragments_;
  postproc::FragmentTracker tracker_;
  int frames_ = 0;
  std::size_t penetrations_ = 0;  ///< particles put back across a wall, whole run
  long retries_ = 0;              ///< halvings of dt, whole run
};

/// The progress line: steps, simulated time, time per step, ETA.
class Progress {
 public:
  Progress(bool enabled, double end_time)
      : enabled_(enabled), end_(end_time), tty_(::isatty(2) != 0) {}
  void update(long step, double t, bool last) {
    if (!enabled_) return;
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!last && wall - printed_ < (tty_ ? 0.25 : 5.0)) return;
    printed_ = wall;
    const double eta = t > 0 ? wall * (end_ - t) / t : 0.0;
    std::fprintf(stderr, "%sstep %6ld  t = %.4e / %.4e s  %7.2f ms/step  ETA %6.1f s%s",
                 tty_ ? "\r" : "", step, t, end_,
                 1e3 * wall / static_cast<double>(std::max(step, 1L)), eta,
                 tty_ && !last ? "" : "\n");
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
  bool tty_;
  Clock::time_point start_ = Clock::now();
  double printed_ = -1e9;
  bool open_line_ = false;  ///< a progress line without its newline is on the terminal
};

}  // namespace

int run_case(const CaseDef& def, const fs::path& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throw InputError(
        {"--out", 0}, "",
        fmt::format("cannot create the output folder '{}': {}", out_dir.string(), ec.message()),
        "Choose a writable folder with --out DIR");
  write_file_atomically(out_dir / "case.resolved.toml", provenance_comment(def) + to_toml(def));

  auto sim = build_simulation(def);
  sim->initialize();
  RunOutput output(def, *sim, out_dir);
  output.record(coupling::StepReport{});
  output.write_frame();
  const double interval = def.output.vtk_interval;
  double next_frame = interval;
  Progress progress(def.output.progress, def.time.end.value());
  try {
    while (sim->is_ongoing()) {
      const coupling::StepReport r = sim->advance();
      output.record(r);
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
                     "gannet: warning: step %ld (t = %.6g s): the %s coupling did not converge in "
                     "%d iterations (relative interface residual %.3g > tolerance %.3g); the "
                     "step is kept. Raise [coupling] max_iterations or lower [time] dt\n",
                     r.step, r.time, def.coupling.scheme.c_str(), r.coupling_iterations,
                     r.coupling_residual, def.coupling.tolerance);
      }
      const bool last = !sim->is_ongoing();
      if (last || (interval > 0.0 && sim->time() >= next_frame - 0.5 * r.dt)) {
        output.write_frame();
        while (interval > 0.0 && next_frame <= sim->time() + 0.5 * r.dt) next_frame += interval;
      }
      progress.update(r.step, sim->time(), last);
    }
  } catch (const NumericalError& e) {
    output.write_frame();
    std::fprintf(stderr,
                 "\ngannet: numerical failure: %s\n"
                 "The last good state (t = %.6g s) is written in %s.\n",
                 e.what(), sim->time(), out_dir.string().c_str());
    return kExitNumerical;
  }
  sim->finalize();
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
  std::fprintf(
      stderr,
      "gannet: %s done: %ld steps to t = %.6g s, %ld retried at a smaller dt, %zu particles put "
      "back across a wall; results in %s\n",
      def.name.c_str(), sim->steps(), sim->time(), output.retries(), output.penetrations(),
      out_dir.string().c_str());
  return kExitSuccess;
}

}  // namespace gannet::cases
