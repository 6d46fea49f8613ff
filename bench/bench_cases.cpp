// Whole runs of the paper's cases (issue "Speed", bench/RESULTS.md): jet_plate, the
// hemispherical bird at the paper's dt = 2e-6 s to 2.5 ms, and the dam break of
// cases/dam_break.toml to 1 s, each once, without output (cases::Run with no folder), with the
// split of a step's wall time (remesh, assemble, solve, move) and its Picard iterations.
//   build/bench/bench_cases                        # all three, about 45 s on 2 cores
//   build/bench/bench_cases --benchmark_filter=Jet # one

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/runner.hpp"

namespace {

using namespace gannet;

void run_case(benchmark::State& state, const std::string& file,
              const std::vector<std::string>& overrides) {
  std::vector<std::string> o = overrides;
  o.push_back("output.progress=false");
  o.push_back("output.render=false");
  const cases::CaseDef def = cases::resolve_case(
      cases::read_case_file(std::filesystem::path(GANNET_SOURCE_DIR) / "cases" / file, o));
  for (auto _ : state) {
    cases::Run::Options options;
    options.progress = false;
    cases::Run run(def, std::move(options));
    double remesh = 0, assemble = 0, solve = 0, move = 0, picard = 0, retries = 0;
    long steps = 0;
    const auto start = std::chrono::steady_clock::now();
    while (run.ongoing()) {
      const coupling::StepReport r = run.step();
      remesh += r.fluid.seconds_remesh, assemble += r.fluid.seconds_assemble;
      solve += r.fluid.seconds_solve, move += r.fluid.seconds_move;
      picard += r.fluid.picard_iterations, retries += r.retries, ++steps;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n = static_cast<double>(steps);
    state.counters["run_s"] = wall;
    state.counters["steps"] = n;
    state.counters["step_ms"] = 1e3 * wall / n;
    state.counters["remesh_ms"] = 1e3 * remesh / n;
    state.counters["assemble_ms"] = 1e3 * assemble / n;
    state.counters["solve_ms"] = 1e3 * solve / n;
    state.counters["move_ms"] = 1e3 * move / n;
    state.counters["picard"] = picard / n;
    state.counters["retries"] = retries;
    state.counters["particles"] = static_cast<double>(run.simulation().fluid().particles().size());
  }
}

void BM_JetPlate(benchmark::State& state) {
  run_case(state, "jet_plate.toml", {});
}
void BM_BirdPlateHemiPaperDt(benchmark::State& state) {
  run_case(state, "bird_plate_hemi.toml", {"time.dt=2e-6", "time.end=0.0025"});
}
void BM_DamBreak(benchmark::State& state) {
  run_case(state, "dam_break.toml", {});
}

BENCHMARK(BM_JetPlate)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_BirdPlateHemiPaperDt)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_DamBreak)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
