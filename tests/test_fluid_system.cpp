// Where the monolithic system has the PSPG term (fluid/system.hpp, stabilised_elements), and
// what leaving it out at the free surface keeps: the term's sum over the continuity rows.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fluid/mesh.hpp"
#include "fluid/system.hpp"

using namespace gannet::fluid;

namespace {

constexpr double kH = 1e-3;  // m

// A free block of 10 x 8 particles, jittered, and its unknowns (no walls): the free-surface
// nodes have p = 0 imposed.
struct FreeBlock {
  std::vector<double> px, py;
  Mesh mesh;
  DofMap dofs;
  NodalFields fields;

  FreeBlock() {
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 10; ++i) {
        px.push_back((i + 0.1 * std::sin(3.0 * i + 7.0 * j)) * kH);
        py.push_back((j + 0.1 * std::cos(5.0 * i + 2.0 * j)) * kH);
      }
    mesh = build_mesh(px, py, {}, {}, {}, {kH, 1.2, 0.4});
    dofs = number_dofs(mesh, px.size(), WallNodes{}, {});
    fields.x = px, fields.y = py;
    fields.un.resize(px.size()), fields.vn.resize(px.size());
    for (std::size_t i = 0; i < px.size(); ++i)  // a swirl and a squeeze, m/s
      fields.un[i] = 3.0 * std::sin(400.0 * py[i]) + 1.0, fields.vn[i] = -2.0 * px[i] / kH;
  }

  // The continuity rows of (A x - b), for unknowns x whose pressures are a parabola and
  // velocities (u^n + (1, -2) m/s), with PSPG scaling velocity U (m/s): tau enters only
  // through U. Zero elsewhere.
  Eigen::VectorXd continuity_rows(PspgSurface surface, double U) const {
    ElementParams q;
    q.gy = -9.81, q.scaling_velocity = U, q.dt = 1e-5;
    PspgSystem system(mesh, dofs, false, surface);
    system.assemble(mesh, dofs, fields, q, {}, 0, false);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.count);
    for (std::size_t n = 0; n < dofs.nodes.size(); ++n) {
      const NodeDofs& d = dofs.nodes[n];
      if (d.u[0] >= 0) x[d.u[0]] = fields.un[n] + 1.0;
      if (d.u[1] >= 0) x[d.u[1]] = fields.vn[n] - 2.0;
      if (d.p >= 0) x[d.p] = 1e5 * (1.0 - std::pow(px[n] / (5 * kH) - 1.0, 2));
    }
    Eigen::VectorXd r = system.matrix() * x - system.rhs();
    for (int k = 0; k < dofs.count; ++k)
      if (!dofs.is_pressure[k]) r[k] = 0.0;
    return r;
  }
};

}  // namespace

// Under PspgSurface::paper every element has the term; under conservative, exactly those with
// no free-surface vertex, on a block without walls (where no free pressure is left without one).
TEST(FluidSystem, ConservativeLeavesTheTermOutOfTheFreeSurfaceElements) {
  const FreeBlock b;
  const std::vector<char> paper = stabilised_elements(b.mesh, b.dofs, PspgSurface::paper);
  const std::vector<char> kept = stabilised_elements(b.mesh, b.dofs, PspgSurface::conservative);
  ASSERT_EQ(kept.size(), b.mesh.triangles.size());
  int surface = 0;
  for (std::size_t e = 0; e < kept.size(); ++e) {
    const auto& t = b.mesh.triangles[e];
    const bool at_surface =
        b.dofs.nodes[t[0]].p < 0 || b.dofs.nodes[t[1]].p < 0 || b.dofs.nodes[t[2]].p < 0;
    surface += at_surface;
    EXPECT_EQ(paper[e], 1) << e;
    EXPECT_EQ(kept[e], at_surface ? 0 : 1) << e;
  }
  EXPECT_GT(surface, 20);
  EXPECT_LT(surface, static_cast<int>(kept.size()));
}

// Each continuity row is its Galerkin part, which does not depend on tau, plus its PSPG part; so
// the rows' difference at two values of tau (U = 1 and 10 m/s) is the PSPG part alone. Its sum
// over the rows is zero to round-off when the term is left out at the free surface, where the
// rows of its vertices are missing, and not when every element has it (the area the paper's
// form carries out through the surface). Scale: the sum of the rows' absolute PSPG parts.
TEST(FluidSystem, WithoutTheTermAtTheSurfaceItsSumOverTheRowsIsZero) {
  const FreeBlock b;
  const Eigen::VectorXd paper =
      b.continuity_rows(PspgSurface::paper, 1.0) - b.continuity_rows(PspgSurface::paper, 10.0);
  const Eigen::VectorXd conservative = b.continuity_rows(PspgSurface::conservative, 1.0) -
                                       b.continuity_rows(PspgSurface::conservative, 10.0);
  const double scale = conservative.cwiseAbs().sum();  // m^2/s
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(std::abs(conservative.sum()), 1e-12 * scale);
  EXPECT_GT(std::abs(paper.sum()), 1e-2 * paper.cwiseAbs().sum());
}

// A wall node under the edge of a film is in elements with free-surface vertices only: those
// keep the term, or its pressure would be held by the incompressibility constraint alone (the
// system was singular on a block that meets a no-slip wall, tests/test_fluid_linear_solver.cpp).
TEST(FluidSystem, AFreePressureKeepsAnElementWithTheTerm) {
  std::vector<double> px{0.0, kH, 2 * kH, 0.5 * kH, 1.5 * kH};
  std::vector<double> py{kH / 3, kH / 3, kH / 3, 1.2 * kH, 1.2 * kH};
  WallNodes walls;
  for (int k = -1; k <= 3; ++k) {
    walls.x.push_back(k * kH), walls.y.push_back(0.0), walls.vx.push_back(0.0),
        walls.vy.push_back(0.0), walls.owner.push_back(0);
    if (k > -1) walls.segments.push_back({k, k + 1});
  }
  const Mesh mesh = build_mesh(px, py, walls.x, walls.y, walls.segments, {kH, 1.2, 0.4});
  const DofMap dofs = number_dofs(mesh, px.size(), walls, {});
  const std::vector<char> kept = stabilised_elements(mesh, dofs, PspgSurface::conservative);
  std::vector<int> with(dofs.nodes.size(), 0), in(dofs.nodes.size(), 0);
  int kept_at_surface = 0;
  for (std::size_t e = 0; e < kept.size(); ++e) {
    bool at_surface = false;
    for (int n : mesh.triangles[e]) ++in[n], with[n] += kept[e], at_surface |= dofs.nodes[n].p < 0;
    kept_at_surface += at_surface && kept[e];
  }
  EXPECT_GT(kept_at_surface, 0);
  int free_pressures = 0;
  for (std::size_t n = 0; n < dofs.nodes.size(); ++n)
    if (dofs.nodes[n].p >= 0 && in[n] > 0) {
      ++free_pressures;
      EXPECT_GT(with[n], 0) << "node " << n;
    }
  EXPECT_GT(free_pressures, 0);
}
