// The weakly compressible fluid's shock (cases/piston.toml, docs/validation.md "The piston"): a
// short run of the piston at 100 m/s against the Rankine-Hugoniot solution for Tait's water.
// `gannet validate piston` checks the whole run at 100 and 300 m/s.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cases/case_reader.hpp"
#include "cases/runner.hpp"
#include "fluid/eos.hpp"
#include "postproc/time_series.hpp"

namespace gannet::cases {
namespace {

namespace fs = std::filesystem;

TEST(Piston, TheShockedWaterIsAtTheHugoniotPressureAndTheMassIsKept) {
  const CaseDef def = resolve_case(
      read_case_file(fs::path(GANNET_SOURCE_DIR) / "cases" / "piston.toml",
                     {"time.end=2.5e-5", "output.progress=false", "output.vtk_interval=0"}));
  cases::Run::Options options;  // no folder: nothing is written
  options.keep_history = true;
  options.progress = false;
  cases::Run run(def, std::move(options));
  ASSERT_EQ(run.run(), 0);
  const postproc::History& h = run.history();
  const auto t = h.column("t"), p = h.column("center.p"), mass = h.column("mass");
  const fluid::Shock shock = fluid::rankine_hugoniot(fluid::Tait::of(def.fluid), 100.0);
  // Behind the shock, after the first contact's transient (5 us): within 5%, as validate.
  double sum = 0.0, span = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k - 1] >= 5e-6) sum += p[k] * (t[k] - t[k - 1]), span += t[k] - t[k - 1];
  EXPECT_NEAR(sum / span / shock.pressure, 1.0, 0.05);
  for (double m : mass) EXPECT_NEAR(m / mass.front(), 1.0, 0.01);
}

}  // namespace
}  // namespace gannet::cases
