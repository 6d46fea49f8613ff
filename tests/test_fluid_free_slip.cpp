// Free slip (fluid/free_slip.hpp): wall tangents, the departure slip that a wall node carries
// into the step, and the slip it ends the step with, on hand-built walls.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/free_slip.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

constexpr double kH = 0.001;  // m

// A mesh over no particles and the given wall nodes, with no triangles: every wall node's slip
// comes from its own last slip, as on a wet wall.
Mesh walls_only(const WallNodes& w) {
  Mesh m;
  m.particle_count = 0;
  m.wall_count = w.size();
  m.in_element.assign(w.size(), 1);
  return m;
}

}  // namespace

// The tangent at a node is the mean of its two segments' directions: along a leg, the leg's.
// There is none (zero) at a right-angle corner, at the polyline's two ends and at a lone node.
// Tolerance 1e-15 (unit vectors).
TEST(FluidFreeSlip, TangentsOfAPolyline) {
  WallNodes w = polyline({{0.0, 0.0}, {2 * kH, 0.0}, {2 * kH, 2 * kH}}, kH);
  w.x.push_back(1.0), w.y.push_back(1.0), w.vx.push_back(0.0), w.vy.push_back(0.0),
      w.owner.push_back(1);
  ASSERT_EQ(w.size(), 6u);
  const std::vector<gannet::Vec2> t = wall_tangents(w);
  const double expected[6][2] = {{0, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 0}, {0, 0}};
  for (std::size_t j = 0; j < w.size(); ++j) {
    EXPECT_NEAR(t[j].x, expected[j][0], 1e-15) << j;
    EXPECT_NEAR(t[j].y, expected[j][1], 1e-15) << j;
  }
}

// A straight wet wall along x with the slip field s(x) = a + b x at its nodes: each node's
// departure slip is the field at its departure point x_j - s_j dt, interpolated linearly
// between the node and its upstream neighbour, which for a linear field is exact:
// a + b (x_j - s_j dt). The upstream end, with no neighbour upstream, keeps its own slip; with
// the flow reversed, upstream is the other side. Tolerance 1e-12 relative.
TEST(FluidFreeSlip, DepartureSlipIsTheUpstreamValue) {
  const WallNodes w = polyline({{0.0, 0.0}, {10 * kH, 0.0}}, kH);
  const std::vector<gannet::Vec2> t(w.size(), {1.0, 0.0});  // the ends too, as on a longer wall
  const std::vector<char> wet(w.size(), 1);
  const double dt = 1e-4;  // s: s dt < h
  for (const double sign : {1.0, -1.0}) {
    const double a = sign * 2.0, b = sign * 500.0;  // m/s, 1/s: s from 2 to 7 m/s
    std::vector<double> s(w.size());
    for (std::size_t j = 0; j < w.size(); ++j) s[j] = a + b * w.x[j];
    const std::vector<double> c = departure_slip(Particles{}, w, wet, s, walls_only(w), t, dt);
    SCOPED_TRACE(sign);
    const std::size_t end = sign > 0 ? 0 : w.size() - 1;  // the upstream end
    for (std::size_t j = 0; j < w.size(); ++j) {
      const double expected = j == end ? s[j] : a + b * (w.x[j] - s[j] * dt);
      EXPECT_NEAR(c[j], expected, 1e-12 * std::abs(expected)) << j;
    }
  }
}

// A node that was dry at t^n takes the mean tangential velocity, relative to the wall, of the
// particles it shares triangles with. One triangle: wall nodes 1 and 2 (at rest, dry) and a
// particle moving at (3, 1) m/s: both take 3 m/s. Tolerance 1e-15 relative.
TEST(FluidFreeSlip, DryNodeTakesTheParticlesSlip) {
  const WallNodes w = polyline({{0.0, 0.0}, {kH, 0.0}}, kH);
  Particles P;
  P.push_back(0.5 * kH, 0.5 * kH, 3.0, 1.0);
  Mesh m;
  m.particle_count = 1, m.wall_count = 2;
  m.triangles = {{1, 2, 0}};
  m.in_element.assign(3, 1);
  const std::vector<double> c =
      departure_slip(P, w, std::vector<char>(2, 0), std::vector<double>(2, 0.0), m,
                     std::vector<gannet::Vec2>(2, {1.0, 0.0}), 1e-4);
  EXPECT_NEAR(c[0], 3.0, 3e-15);
  EXPECT_NEAR(c[1], 3.0, 3e-15);
}

// The slip that a step ends with is the solution's tangential velocity relative to the wall
// at wet nodes, 0 at dry ones. Wall nodes are nodes np + j of the solution. Exact.
TEST(FluidFreeSlip, EndSlipIsRelativeTangentialVelocity) {
  WallNodes w = polyline({{0.0, 0.0}, {kH, 0.0}, {2 * kH, 0.0}}, kH);
  w.vx = {1.0, 1.0, 1.0};
  const std::size_t np = 2;
  const std::vector<double> ux = {9.0, 9.0, 4.0, 2.5, 7.0}, uy = {9.0, 9.0, 0.0, 0.0, 0.0};
  const std::vector<double> s =
      end_slip(w, std::vector<gannet::Vec2>(3, {1.0, 0.0}), {1, 1, 0}, ux, uy, np);
  EXPECT_EQ(s, (std::vector<double>{3.0, 1.5, 0.0}));
}
