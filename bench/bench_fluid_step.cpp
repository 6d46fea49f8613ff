// Time per PFEM step of the fluid solver, split into remesh, assembly, solve and move.
//
//   jet:      the paper's jet, a 20 x 100 mm rectangle of 21 x 101 particles at 10 m/s onto a
//             rigid plate, warmed up 60 steps into established contact;
//   block10k, block100k: square blocks of 100 x 100 and 316 x 316 particles falling at 5 m/s
//             onto a plate that spans them, warmed up 10 steps into contact.
//
// Each case runs with both linear solvers, UMFPACK and FGMRES (`--benchmark_filter=fgmres` picks
// one). Warm-up runs once per case (with UMFPACK), outside the timed loop. Steps are taken with
// coupling::Simulation's time-step controller (retries at dt/2, the reduced dt held for
// `--hold_steps=N` accepted steps, 4 by default as time.hold_steps), its state carried from the
// warm-up into the timed steps. A held step covers less simulated time, so besides the wall time
// per accepted step the bench gives the wall time per nominal dt of simulated time. After the
// benchmarks, main prints for each solver the per-Picard-iteration cost of the jet and the growth
// exponents from the 10k to the 100k block, beside their targets.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "common/error.hpp"
#include "fluid/fluid_solver.hpp"

namespace {

using gannet::Box;
using gannet::fluid::FluidDef;
using gannet::fluid::FluidSolver;
using gannet::fluid::LinearSolverKind;
using gannet::fluid::Particles;
using gannet::fluid::StepStats;
using gannet::fluid::WallNodes;

constexpr double kH = 1.0e-3;  // particle spacing h, m

// Targets (print only): Picard iteration cost at the 2000-particle jet, and step-time growth.
constexpr double kTargetPicardMs = 5.0;  // ms per Picard iteration (assembly + solve)
constexpr double kTargetExponent = 1.3;  // t ~ N^exponent from 10k to 100k particles

struct Case {
  FluidDef def;
  Particles particles;
  WallNodes walls;
  double dt = 0.0;  // s
  int warmup = 0;   // steps before timing
};

/// A rigid plate y = 0 from x0 to x1, m, with nodes at spacing h; the fluid is above (the left
/// of each segment a -> b, ordered along +x).
WallNodes plate(double x0, double x1) {
  WallNodes w;
  const int n = static_cast<int>(std::lround((x1 - x0) / kH));
  for (int k = 0; k <= n; ++k) {
    w.x.push_back(x0 + k * kH), w.y.push_back(0.0);
    w.vx.push_back(0.0), w.vy.push_back(0.0), w.owner.push_back(0);
    if (k > 0) w.segments.push_back({k - 1, k});
  }
  return w;
}

/// An nx x ny lattice at spacing h, centred on x = 0, its lower edge at y0, m, moving at
/// (0, vy), m/s.
Particles lattice(int nx, int ny, double y0, double vy) {
  Particles P;
  const double x0 = -0.5 * (nx - 1) * kH;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) P.push_back(x0 + i * kH, y0 + j * kH, 0.0, vy);
  return P;
}

FluidDef fluid_def(double velocity, Box domain, double gravity_y) {
  FluidDef d;
  d.density = 1000.0;    // kg/m^3
  d.viscosity = 1.0e-3;  // Pa s
  d.spacing = kH;
  d.scaling_velocity = velocity;  // m/s
  d.gravity = {0.0, gravity_y};   // m/s^2
  d.domain = domain;
  return d;
}

/// The jet of the paper: 21 x 101 particles at (0, -10) m/s, 1 mm above the plate.
Case jet() {
  const double u = 10.0;  // m/s
  return {fluid_def(u, {{-0.3, -0.2}, {0.3, 0.3}}, 0.0), lattice(21, 101, kH, -u), plate(-0.1, 0.1),
          kH / (3.0 * u), 60};
}

/// An n x n block at (0, -5) m/s, 1 mm above a plate 1.2 times its width, under gravity 9.81 m/s^2.
Case block(int n) {
  const double u = 5.0;                                // m/s
  const double w = (n - 1) * kH;                       // block width, m
  const double half = std::round(0.6 * (n - 1)) * kH;  // plate half-span, a multiple of h, m
  const Box domain{{-1.5 * w, -0.5 * w}, {1.5 * w, 1.5 * w}};
  return {fluid_def(u, domain, -9.81), lattice(n, n, kH, -u), plate(-half, half), kH / (3.0 * u),
          10};
}

/// Measured per-step wall time and particle count of each case, for the summary in main.
struct Measured {
  double particles = 0.0, step_s = 0.0, picard_ms = 0.0;
  double nominal_step_s = 0.0;  // wall time per nominal dt of simulated time
  double picard_per_step = 0.0;
};
std::map<std::string, Measured> g_measured;

/// Accepted steps at a reduced dt before it doubles back (time.hold_steps; `--hold_steps=N`).
int g_hold_steps = 4;

/// The time-step controller of coupling::Simulation::advance: a step that throws NumericalError
/// leaves the state unchanged, and is retried with dt halved, up to 4 times (max_retries); the
/// dt that worked is kept for g_hold_steps accepted steps, then doubles, back up to the nominal.
struct Controller {
  double nominal = 0.0, dt_try = 0.0;  // s
  int hold = 0;

  /// One accepted step; adds its halvings to `retries` and its dt, s, to `simulated`.
  StepStats advance(FluidSolver& solver, const WallNodes& walls, int& retries, double& simulated) {
    double dt = dt_try;
    for (int attempt = 0;; ++attempt, dt *= 0.5) {
      try {
        const StepStats s = solver.step(dt, walls);
        simulated += dt;
        if (attempt > 0) {
          dt_try = dt, hold = g_hold_steps;
        } else if (hold > 0) {
          --hold;
        }
        if (hold == 0 && dt_try < nominal)
          dt_try = std::min(nominal, 2.0 * dt_try), hold = g_hold_steps;
        return s;
      } catch (const gannet::NumericalError&) {
        if (attempt == 4) throw;
        ++retries;
      }
    }
  }
};

void BM_FluidStep(benchmark::State& state, const std::string& name, Case (*make)(),
                  LinearSolverKind kind) {
  // Warm up once per case, with UMFPACK, outside the timed loop: both solvers then start from the
  // same state and solve the same systems (the two runs' trajectories would drift apart).
  static std::map<std::string, std::pair<FluidSolver::State, Controller>> warm;
  const std::string case_name = name.substr(0, name.find('/'));
  Case c = make();
  FluidDef timed_def = c.def;
  timed_def.linear_solver = kind;
  FluidSolver solver(timed_def, c.particles);
  int k = 0, retries = 0;
  double simulated = 0.0;  // s
  Controller controller{c.dt, c.dt};
  try {
    auto it = warm.find(case_name);
    if (it == warm.end()) {
      c.def.linear_solver = LinearSolverKind::umfpack;
      FluidSolver warmer(c.def, c.particles);
      warmer.initialize(c.walls);
      Controller warm_controller{c.dt, c.dt};
      for (; k < c.warmup; ++k) warm_controller.advance(warmer, c.walls, retries, simulated);
      it = warm.emplace(case_name, std::make_pair(warmer.save_state(), warm_controller)).first;
    }
    solver.restore_state(it->second.first);
    controller = it->second.second;
  } catch (const gannet::NumericalError& e) {
    state.SkipWithError(("warm-up step " + std::to_string(k + 1) + " failed: " + e.what()).c_str());
    return;
  }
  const int warmup_retries = retries;
  retries = 0;
  simulated = 0.0;

  // Sums over the timed steps: wall time and its parts, s; Picard iterations; particles; dofs.
  double wall = 0, remesh = 0, assemble = 0, solve = 0, move = 0;  // s
  double picard = 0, particles = 0, dofs = 0, krylov = 0, fallbacks = 0;
  for (auto _ : state) {
    StepStats s;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      s = controller.advance(solver, c.walls, retries, simulated);
    } catch (const gannet::NumericalError& e) {
      state.SkipWithError((std::string("step failed: ") + e.what()).c_str());
      break;
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    remesh += s.seconds_remesh, assemble += s.seconds_assemble, solve += s.seconds_solve;
    move += s.seconds_move, picard += s.picard_iterations;
    krylov += s.linear_iterations, fallbacks += s.linear_fallbacks;
    particles += static_cast<double>(solver.particles().size());
    dofs += static_cast<double>(s.dofs);
  }
  if (state.error_occurred()) return;

  using benchmark::Counter;
  const auto avg = [](double v) { return Counter(v, Counter::kAvgIterations); };
  state.counters["step_ms"] = avg(1e3 * wall);  // wall time of a step, failed attempts included
  // Wall time per nominal dt of simulated time: a step held at dt/2 counts as half a step.
  const double nominal_steps = simulated / c.dt;
  state.counters["nominal_step_ms"] = 1e3 * wall / nominal_steps;
  state.counters["dt_ratio"] = avg(simulated / c.dt);  // mean dt over the nominal
  state.counters["remesh_ms"] = avg(1e3 * remesh);
  state.counters["assemble_ms"] = avg(1e3 * assemble);
  state.counters["solve_ms"] = avg(1e3 * solve);
  state.counters["move_ms"] = avg(1e3 * move);
  state.counters["picard"] = avg(picard);  // Picard iterations per step
  state.counters["ms_per_picard"] = 1e3 * (assemble + solve) / picard;
  state.counters["particles"] = avg(particles);
  state.counters["dofs"] = avg(dofs);
  state.counters["krylov_per_picard"] = krylov / picard;  // FGMRES iterations per solve
  state.counters["fallbacks"] = fallbacks;                // solves handed from FGMRES to UMFPACK
  state.counters["retries"] = retries;                    // halvings of dt in the timed steps
  state.counters["warmup_retries"] = warmup_retries;

  const double n = static_cast<double>(state.iterations());
  g_measured[name] = {particles / n, wall / n, 1e3 * (assemble + solve) / picard,
                      wall / nominal_steps, picard / n};
}

Case block10k() {
  return block(100);
}
Case block100k() {
  return block(316);
}

/// Registers every case with each solver, as "<case>/<solver>".
void register_cases() {
  // Timed steps per case, UMFPACK and FGMRES. The blocks' retries come in bursts at the impact
  // corners, so a few steps say little about their mean: FGMRES, the default, is timed over
  // more (UMFPACK's 100k step costs about 20 s, and its row is for comparison only).
  struct Entry {
    const char* name;
    Case (*make)();
    int umfpack_steps, fgmres_steps;
  };
  const Entry cases[] = {
      {"jet", jet, 20, 20}, {"block10k", block10k, 10, 10}, {"block100k", block100k, 3, 8}};
  const std::pair<const char*, LinearSolverKind> solvers[] = {
      {"umfpack", LinearSolverKind::umfpack}, {"fgmres", LinearSolverKind::fgmres}};
  for (const Entry& c : cases)
    for (const auto& [solver, kind] : solvers) {
      const std::string name = std::string(c.name) + "/" + solver;
      benchmark::RegisterBenchmark(("BM_FluidStep/" + name).c_str(), BM_FluidStep, name, c.make,
                                   kind)
          ->Iterations(kind == LinearSolverKind::umfpack ? c.umfpack_steps : c.fgmres_steps)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

}  // namespace

int main(int argc, char** argv) {
  // Our one flag, taken out before Google Benchmark reads the rest.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--hold_steps=", 0) == 0) {
      g_hold_steps = std::stoi(a.substr(13));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  register_cases();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  std::printf("\nTargets (step time: wall time of FluidSolver::step, failed attempts included):\n");
  for (const char* solver : {"umfpack", "fgmres"}) {
    const auto measured = [&](const char* c) {
      return g_measured.find(std::string(c) + "/" + solver);
    };
    if (auto it = measured("jet"); it != g_measured.end())
      std::printf(
          "  %s, jet, %.0f particles: %.2f ms per Picard iteration (target <= %.1f ms): %s\n",
          solver, it->second.particles, it->second.picard_ms, kTargetPicardMs,
          it->second.picard_ms <= kTargetPicardMs ? "met" : "NOT met");
    const auto a = measured("block10k"), b = measured("block100k");
    if (a != g_measured.end() && b != g_measured.end()) {
      const double ratio = b->second.particles / a->second.particles;
      const auto growth = [&](double big, double small) {
        return std::log(big / small) / std::log(ratio);
      };
      const double per_nominal = growth(b->second.nominal_step_s, a->second.nominal_step_s);
      std::printf(
          "  %s, growth 10k -> 100k over %.0f / %.0f particles, hold_steps = %d:\n"
          "    per nominal step (wall time per dt of simulated time): %.3f s / %.3f s: N^%.2f "
          "(target <= N^%.1f): %s\n"
          "    per accepted step: %.3f s / %.3f s: N^%.2f; per Picard iteration: %.0f / %.1f ms: "
          "N^%.2f; Picard iterations per step %.2f / %.2f\n",
          solver, b->second.particles, a->second.particles, g_hold_steps, b->second.nominal_step_s,
          a->second.nominal_step_s, per_nominal, kTargetExponent,
          per_nominal <= kTargetExponent ? "met" : "NOT met", b->second.step_s, a->second.step_s,
          growth(b->second.step_s, a->second.step_s), b->second.picard_ms, a->second.picard_ms,
          growth(b->second.picard_ms, a->second.picard_ms), b->second.picard_per_step,
          a->second.picard_per_step);
    }
  }
  return 0;
}
