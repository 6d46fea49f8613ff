// The P1/P1 PSPG element matrix of one triangle, against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fluid/pspg.hpp"

using namespace gannet::fluid;

// Triangle (0,0), (1,0), (0,1) m: area A = 1/2, shape gradients b = (-1, 1, 0), c = (-1, 0, 1)
// 1/m. rho = 1000 kg/m^3, mu = 1e-3 Pa s, U = 1 m/s, dt = 0.1 s, g = (0, -10) m/s^2,
// u^n = (1, 2) m/s at every node. h_e = 2 sqrt(A/pi) = 0.797885 m, tau = h_e/(2U) = 0.398942 s,
// lumped mass rho A/3 = 166.667 kg/m.
TEST(PspgElement, MatchesHandValues) {
  ElementParams q;
  q.density = 1000.0, q.viscosity = 1e-3, q.gx = 0.0, q.gy = -10.0, q.scaling_velocity = 1.0,
  q.dt = 0.1;
  const ElementSystem e = pspg_element({0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {2, 2, 2}, q);
  const double tau = std::sqrt(0.5 / std::numbers::pi);
  EXPECT_NEAR(e.area, 0.5, 1e-15);
  EXPECT_NEAR(e.tau, tau, 1e-12);
  auto a = [&](int r, int c) { return e.a[9 * r + c]; };
  enum { u1, v1, p1, u2, v2, p2, u3, v3, p3 };
  const double tol = 1e-9;
  // mass/dt + mu A (2 b1 b1 + c1 c1) = 1666.667 + 1.5e-3
  EXPECT_NEAR(a(u1, u1), 1000.0 * 0.5 / 3.0 / 0.1 + 1e-3 * 0.5 * 3.0, tol);
  // mu A (b2 b2 + 2 c2 c2) = 0.5e-3, no mass: lumped
  EXPECT_NEAR(a(v2, v2), 1000.0 * 0.5 / 3.0 / 0.1 + 0.5e-3, tol);
  EXPECT_NEAR(a(u1, v2), 1e-3 * 0.5 * -1.0 * 1.0, tol);  // mu A c1 b2
  EXPECT_NEAR(a(v1, u3), 1e-3 * 0.5 * -1.0 * 1.0, tol);  // mu A b1 c3
  EXPECT_NEAR(a(u3, v2), 1e-3 * 0.5 * 1.0 * 1.0, tol);   // mu A c3 b2
  EXPECT_NEAR(a(u1, p2), -(0.5 / 3.0) * -1.0, tol);      // -(A/3) b1
  EXPECT_NEAR(a(v3, p1), -(0.5 / 3.0) * 1.0, tol);       // -(A/3) c3
  // (A/3)(b2 + (tau/dt) b1) = (1/6)(1 - 3.98942)
  EXPECT_NEAR(a(p1, u2), (1.0 - tau / 0.1) / 6.0, tol);
  EXPECT_NEAR(a(p3, v3), (1.0 + tau / 0.1) / 6.0, tol);  // (A/3)(c3 + (tau/dt) c3)
  // (tau/rho) A (b1 b1 + c1 c1) = 3.98942e-4
  EXPECT_NEAR(a(p1, p1), tau / 1000.0 * 0.5 * 2.0, 1e-15);
  EXPECT_NEAR(a(p2, p3), 0.0, 1e-15);  // b2 b3 + c2 c3 = 0
  // Momentum right side: mass (u^n/dt + g).
  EXPECT_NEAR(e.b[u1], 1000.0 * 0.5 / 3.0 * (1.0 / 0.1), tol);
  EXPECT_NEAR(e.b[v1], 1000.0 * 0.5 / 3.0 * (2.0 / 0.1 - 10.0), tol);
  // Continuity right side of node 1: (tau/dt)(A/3) sum_j (b1 u_j + c1 v_j) + tau A (c1 g_y)
  //   = 3.98942 / 6 * 3 * (-1 - 2) + 0.398942 * 0.5 * 10 = -3.98942
  EXPECT_NEAR(e.b[p1], tau / 0.1 / 6.0 * -9.0 + tau * 0.5 * 10.0, tol);
  EXPECT_NEAR(e.b[p1], -tau * 10.0, tol);
}

// The residual of the momentum rows is A x - b: zero for the element's own solution rows.
TEST(PspgElement, MomentumResidualIsAxMinusB) {
  ElementParams q;
  const ElementSystem e = pspg_element({0, 2, 0}, {0, 0, 1}, {0, 0, 0}, {0, 0, 0}, q);
  std::array<double, 9> x{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const auto r = momentum_residual(e, x);
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 2; ++d) {
      double expected = -e.b[3 * a + d];
      for (int c = 0; c < 9; ++c) expected += e.a[9 * (3 * a + d) + c] * x[c];
      EXPECT_DOUBLE_EQ(r[2 * a + d], expected);
    }
}

// An element without the PSPG term (ElementParams::stabilised false): its continuity rows are
// (q, div u) alone, (A/3)(b_j, c_j) against node j's velocity, with no pressure block and no
// gravity on the right; its momentum rows are unchanged. Same triangle as above.
TEST(PspgElement, WithoutTheTermTheContinuityIsGalerkinOnly) {
  ElementParams q;
  q.gy = -10.0, q.dt = 0.1;
  const ElementSystem with = pspg_element({0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {2, 2, 2}, q);
  q.stabilised = false;
  const ElementSystem e = pspg_element({0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {2, 2, 2}, q);
  const std::array<double, 3> b{-1, 1, 0}, c{-1, 0, 1};
  for (int i = 0; i < 3; ++i) {
    const int pi = 3 * i + 2;
    for (int j = 0; j < 3; ++j) {
      EXPECT_DOUBLE_EQ(e.a[9 * pi + 3 * j], b[j] / 6.0) << i << j;
      EXPECT_DOUBLE_EQ(e.a[9 * pi + 3 * j + 1], c[j] / 6.0) << i << j;
      EXPECT_EQ(e.a[9 * pi + 3 * j + 2], 0.0) << i << j;
    }
    EXPECT_EQ(e.b[pi], 0.0) << i;
    for (int d = 0; d < 2; ++d) {
      const int row = 3 * i + d;
      EXPECT_EQ(e.b[row], with.b[row]);
      for (int col = 0; col < 9; ++col) EXPECT_EQ(e.a[9 * row + col], with.a[9 * row + col]);
    }
  }
  EXPECT_EQ(e.tau, with.tau);  // still reported, for the Schur approximation's scale
}

// The element's pressure Laplacian against hand values: A (b_i b_j + c_i c_j) with A = 1/2.
TEST(PspgElement, PressureLaplacianMatchesHandValues) {
  const std::array<double, 9> l = pressure_laplacian({0, 1, 0}, {0, 0, 1});
  const std::array<double, 9> expected{1.0, -0.5, -0.5, -0.5, 0.5, 0.0, -0.5, 0.0, 0.5};
  for (int k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(l[k], expected[k]) << k;
}
