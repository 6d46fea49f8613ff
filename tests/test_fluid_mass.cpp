// The fluid's mass bookkeeping: particles carry reference volumes through remeshing, and the mass
// correction (FluidDef::mass_correction) restores a fragment's area to the sum of them.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "common/error.hpp"
#include "fluid/fluid_solver.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

double max_speed(const Particles& P) {
  double u = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) u = std::max(u, std::hypot(P.vx[i], P.vy[i]));
  return u;
}

}  // namespace

// Reference volumes and the correction's state follow their particles through compaction and
// reordering, like every other per-particle array.
TEST(FluidMass, ParticleArraysCarryVolumes) {
  Particles P;
  for (int i = 0; i < 4; ++i) P.push_back(i, 0.0, 0.0, 0.0, 0.0, 10.0 + i);
  EXPECT_EQ(P.volume, (std::vector<double>{10.0, 11.0, 12.0, 13.0}));
  P.dilatation = {0.1, 0.2, 0.3, 0.4};
  P.compact({1, 0, 1, 1});
  EXPECT_EQ(P.volume, (std::vector<double>{10.0, 12.0, 13.0}));
  P.permute({2, 0, 1});
  EXPECT_EQ(P.volume, (std::vector<double>{13.0, 10.0, 12.0}));
  EXPECT_EQ(P.dilatation, (std::vector<double>{0.4, 0.1, 0.3}));
  Particles Q;
  Q.push_back(0.0, 0.0, 0.0, 0.0);
  EXPECT_LT(Q.volume[0], 0.0);  // unset: the first mesh that holds it gives it its share
}

// The first mesh gives every particle its share of the domain: they add up to its area exactly.
TEST(FluidMass, FirstMeshSharesTheAreaOut) {
  const double h = 0.001;
  FluidSolver fluid(water(h, 1.0), block(12, 9, h, 0.0, 0.0));
  fluid.initialize(WallNodes{});
  EXPECT_NEAR(total(fluid.particles().volume), 11 * 8 * h * h, 1e-9 * h * h);
  EXPECT_NEAR(fluid.area(), 11 * 8 * h * h, 1e-9 * h * h);
}

// A block at rest whose particles stand for 1% more fluid than its mesh holds grows to that
// area, within 0.05% of it, in 400 steps, and comes back to rest (speeds under 1e-3 m/s). On
// the way no particle moves faster than the largest correction allows: a dilatation of 1e-3
// of the area per step, which moves a corner of the block at 1e-3 / 2 times its distance from
// the centre per step. Without the correction the same block keeps its area to round-off.
TEST(FluidMass, CorrectionRestoresTheReferenceArea) {
  const double h = 0.001, U = 1.0, dt = h / (3 * U);
  for (const double beta : {0.0, 0.1}) {
    FluidDef def = water(h, U);
    def.mass_correction = beta;
    FluidSolver fluid(def, block(15, 15, h, 0.0, 0.0));
    fluid.initialize(WallNodes{});
    const double a0 = fluid.area();
    FluidSolver::State s = fluid.save_state();
    for (double& v : s.particles.volume) v *= 1.01;
    fluid.restore_state(s);
    const double reference = total(fluid.particles().volume);
    double fastest = 0.0;
    for (int k = 0; k < 400; ++k) {
      fluid.step(dt, WallNodes{});
      fastest = std::max(fastest, max_speed(fluid.particles()));
    }
    SCOPED_TRACE(beta);
    EXPECT_NEAR(total(fluid.particles().volume), reference, 1e-12 * reference);
    if (beta == 0.0) {
      EXPECT_NEAR(fluid.area(), a0, 1e-9 * a0);
      EXPECT_EQ(fastest, 0.0);
    } else {
      EXPECT_NEAR(fluid.area(), reference, 5e-4 * a0);
      EXPECT_LT(max_speed(fluid.particles()), 1e-3);
      EXPECT_LT(fastest, 0.5e-3 * std::hypot(7 * h, 7 * h) / dt);
    }
  }
}

// A block 15 h wide and 60 h tall that hits a plate at 10 m/s and spreads over it, with
// particles added and removed and spray flying off: the reference volumes add up to the initial
// area at every step (to round-off), and the fluid domain's area stays within 1% of it
// (docs/validation.md). The contact alone makes area: the block meets the plate less than
// contact_distance h away, and that strip becomes fluid at once, 1/3 h over its width here, or
// 0.56% of the area; so a block much shorter than this could not meet 1% at all.
TEST(FluidMass, ImpactKeepsTheAreaWithinOnePercent) {
  const double h = 0.001, u0 = 10.0, dt = h / (3 * u0);
  FluidSolver fluid(water(h, u0), block(16, 61, h, -0.0075, h, 0.0, -u0));
  const WallNodes walls = polyline({{-0.1, 0.0}, {0.1, 0.0}}, h);
  fluid.initialize(walls);
  const double a0 = fluid.area();
  ASSERT_NEAR(a0, 15 * 60 * h * h, 1e-9 * a0);
  int changed = 0;
  double worst = 0.0;
  for (int k = 0; k < 150; ++k) {
    StepStats st;
    for (double d = dt;; d *= 0.5) {  // a failed step leaves the state unchanged: retry at dt/2
      try {
        st = fluid.step(d, walls);
        break;
      } catch (const gannet::NumericalError& e) {
        ASSERT_GT(d, dt / 16) << "step " << k << " fails at dt/16: " << e.what();
      }
    }
    changed += st.added + st.removed;
    EXPECT_NEAR(total(fluid.particles().volume), a0, 1e-12 * a0) << "step " << k;
    worst = std::max(worst, std::abs(fluid.area() / a0 - 1.0));
  }
  EXPECT_GT(changed, 0);  // remeshing did add or remove particles
  EXPECT_LT(worst, 0.01);
}

// A block pulled apart: its left half moves at -U, its right half at +U, until it tears into two
// bodies. At the split the parts share the block's reference volume in proportion to their
// areas, although the particles of the new surfaces were interior ones (of twice a surface
// particle's share) when the volumes were set. The total reference volume is unchanged, to
// round-off.
TEST(FluidMass, PartsOfASplitShareTheVolumeByArea) {
  const double h = 0.001, U = 2.0, dt = h / (3 * U);
  Particles P = block(20, 10, h, 0.0, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) P.vx[i] = P.x[i] < 9.5 * h ? -U : U;
  FluidDef def = water(h, U);
  def.picard_max_iterations = 30;
  FluidSolver fluid(def, P);
  fluid.initialize(WallNodes{});
  const double volume0 = total(fluid.particles().volume);
  int step = 0;
  for (; step < 100 && fluid.mesh().fragment_count < 2; ++step) fluid.step(dt, WallNodes{});
  ASSERT_EQ(fluid.mesh().fragment_count, 2) << "no split after " << step << " steps";
  const Particles& Q = fluid.particles();
  const Mesh& mesh = fluid.mesh();
  std::vector<double> volume(2, 0.0), area(2, 0.0);
  for (std::size_t i = 0; i < Q.size(); ++i)
    if (mesh.fragment[i] >= 0) volume[mesh.fragment[i]] += Q.volume[i];
  for (const auto& t : mesh.triangles) {
    const double a = 0.5 * std::abs((Q.x[t[1]] - Q.x[t[0]]) * (Q.y[t[2]] - Q.y[t[0]]) -
                                    (Q.x[t[2]] - Q.x[t[0]]) * (Q.y[t[1]] - Q.y[t[0]]));
    area[mesh.fragment[t[0]]] += a;
  }
  EXPECT_NEAR(total(Q.volume), volume0, 1e-12 * volume0);
  // Both parts hold the same reference volume per unit area, to within what the step's motion
  // changes after the sharing (0.09% measured). Without the sharing they differed by 3%: 1.027
  // and 0.997, the new surface's particles of each part counting an interior share each.
  EXPECT_NEAR(volume[0] / area[0], volume[1] / area[1], 2e-3);
}
