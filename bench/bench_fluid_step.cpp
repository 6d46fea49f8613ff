// Time per PFEM step of the fluid solver, split into remesh, assembly, solve and move.
//
//   jet:      the paper's jet, a 20 x 100 mm rectangle of 21 x 101 particles at 10 m/s onto a
//             rigid plate, warmed up 60 steps into established contact;
//   block10k, block100k: square blocks of 100 x 100 and 316 x 316 particles falling at 5 m/s
//             onto a plate that spans them, warmed up 10 steps into contact.
//
// Each case runs with both linear solvers, UMFPACK and FGMRES (`--benchmark_filter=fgmres` picks
// one). Warm-up runs once per case and solver, outside the timed loop. After the benchmarks, main
// prints for each solver the per-Picard-iteration cost of the jet and the growth exponent of the
// step time from the 10k to the 100k block, beside their targets.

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
};
std::map<std::string, Measured> g_measured;

/// One step as coupling::Simulation takes it: a step that throws NumericalError leaves the state
/// unchanged, and is retried with dt halved, up to 4 times (cases/jet_plate.toml max_retries).
StepStats advance(FluidSolver& solver, const Case& c, int& retries) {
  double dt = c.dt;
  for (int attempt = 0;; ++attempt, dt *= 0.5) {
    try {
      return solver.step(dt, c.walls);
    } catch (const gannet::NumericalError&) {
      if (attempt == 4) throw;
      ++retries;
    }
  }
}

void BM_FluidStep(benchmark::State& state, const std::string& name, Case (*make)(),
                  LinearSolverKind kind) {
  // Warm up once per case, with UMFPACK, outside the timed loop: both solvers then start from the
  // same state and solve the same systems (the two runs' trajectories would drift apart).
  static std::map<std::string, FluidSolver::State> warm;
  const std::string case_name = name.substr(0, name.find('/'));
  Case c = make();
  FluidDef timed_def = c.def;
  timed_def.linear_solver = kind;
  FluidSolver solver(timed_def, c.particles);
  int k = 0, retries = 0;
  try {
    auto it = warm.find(case_name);
    if (it == warm.end()) {
      c.def.linear_solver = LinearSolverKind::umfpack;
      FluidSolver warmer(c.def, c.particles);
      warmer.initialize(c.walls);
      for (; k < c.warmup; ++k) advance(warmer, c, retries);
      it = warm.emplace(case_name, warmer.save_state()).first;
    }
    solver.restore_state(it->second);
  } catch (const gannet::NumericalError& e) {
    state.SkipWithError(("warm-up step " + std::to_string(k + 1) + " failed: " + e.what()).c_str());
    return;
  }
  const int warmup_retries = retries;
  retries = 0;

  // Sums over the timed steps: wall time and its parts, s; Picard iterations; particles; dofs.
  double wall = 0, remesh = 0, assemble = 0, solve = 0, move = 0;  // s
  double picard = 0, particles = 0, dofs = 0, krylov = 0, fallbacks = 0;
  for (auto _ : state) {
    StepStats s;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      s = advance(solver, c, retries);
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
  state.counters["remesh_ms"] = avg(1e3 * remesh);
  state.counters["assemble_ms"] = avg(1e3 * assemble);
  state.counters["solve_ms"] = avg(1e3 * solve);
  state.counters["move_ms"] = avg(1e3 * move);
  state.counters["picard"] = avg(picard);  // Picard iterations per step
  state.counters["ms_per_picard"] = 1e3 * (assemble + solve) / picard;
  state.counters["particles"] = avg(particles);
  state.counters["dofs"] = avg(dofs);
  state.counters["krylov_per_picard"] = krylov / picard;  // FGMRES iterations per solve
  state.counters["fallbacks"] = fallbacks;  // solves handed from FGMRES to UMFPACK
  state.counters["retries"] = retries;      // halvings of dt in the timed steps
  state.counters["warmup_retries"] = warmup_retries;

  const double n = static_cast<double>(state.iterations());
  g_measured[name] = {particles / n, wall / n, 1e3 * (assemble + solve) / picard};
}

Case block10k() { return block(100); }
Case block100k() { return block(316); }

/// Registers every case with each solver, as "<case>/<solver>".
void register_cases() {
  struct Entry {
    const char* name;
    Case (*make)();
    int steps;
  };
  const Entry cases[] = {{"jet", jet, 20}, {"block10k", block10k, 5}, {"block100k", block100k, 3}};
  const std::pair<const char*, LinearSolverKind> solvers[] = {{"umfpack", LinearSolverKind::umfpack},
                                                              {"fgmres", LinearSolverKind::fgmres}};
  for (const Entry& c : cases)
    for (const auto& [solver, kind] : solvers) {
      const std::string name = std::string(c.name) + "/" + solver;
      benchmark::RegisterBenchmark(("BM_FluidStep/" + name).c_str(), BM_FluidStep, name, c.make, kind)
          ->Iterations(c.steps)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_cases();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  std::printf("\nTargets (step time: wall time of FluidSolver::step, retries included):\n");
  for (const char* solver : {"umfpack", "fgmres"}) {
    const auto measured = [&](const char* c) { return g_measured.find(std::string(c) + "/" + solver); };
    if (auto it = measured("jet"); it != g_measured.end())
      std::printf("  %s, jet, %.0f particles: %.2f ms per Picard iteration (target <= %.1f ms): %s\n",
                  solver, it->second.particles, it->second.picard_ms, kTargetPicardMs,
                  it->second.picard_ms <= kTargetPicardMs ? "met" : "NOT met");
    const auto a = measured("block10k"), b = measured("block100k");
    if (a != g_measured.end() && b != g_measured.end()) {
      const double exponent = std::log(b->second.step_s / a->second.step_s) /
                              std::log(b->second.particles / a->second.particles);
      std::printf(
          "  %s, growth 10k -> 100k: %.3f s / %.3f s per step over %.0f / %.0f particles: "
          "N^%.2f (target <= N^%.1f): %s\n",
          solver, b->second.step_s, a->second.step_s, b->second.particles, a->second.particles,
          exponent, kTargetExponent, exponent <= kTargetExponent ? "met" : "NOT met");
    }
  }
  return 0;
}
