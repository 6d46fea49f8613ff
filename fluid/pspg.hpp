#pragma once
// The P1/P1 PSPG element of the monolithic system (10) of Cerquaglia et al. 2017: incompressible
// Navier-Stokes in the Lagrangian frame (no convective term), implicit Euler, lumped mass.
//
// Local dofs are ordered (u1, v1, p1, u2, v2, p2, u3, v3, p3). Rows 3a and 3a+1 are node a's
// momentum equations, row 3a+2 its continuity equation:
//   momentum:   rho/dt M (u - u^n) + 2 mu (eps(w), eps(u)) - (div w, p) = (w, rho g)
//   continuity: (q, div u) + tau/rho (grad q, rho (u - u^n)/dt + grad p - rho g)
//                 = (1 - f) (q, div u^n), f = divergence_removed (1 at the nominal dt)
// (the tau term only in a stabilised element, ElementParams::stabilised)
// with tau = h_e / (2 U) (the paper's) or the Tezduyar-Shakib form bounded by dt, and h_e the
// diameter of the circle of the element's area.

#include <array>

#include "fluid/fluid_def.hpp"

namespace gannet::fluid {

/// Physical and numerical constants that one element needs.
struct ElementParams {
  double density = 1000.0;            ///< rho, kg/m^3
  double viscosity = 1.0e-3;          ///< mu, Pa s
  double gx = 0.0, gy = 0.0;          ///< gravity, m/s^2
  double scaling_velocity = 1.0;      ///< U of tau, m/s
  double dt = 1.0e-5;                 ///< time step, s
  PspgTau tau_form = PspgTau::paper;  ///< the form of tau
  /// The fraction of the divergence of u^n on this mesh that the step removes: 1 at the nominal
  /// time step, dt / nominal dt in a shorter one (the rest stays for the next steps).
  double divergence_removed = 1.0;
  /// false: the element has no PSPG term, and its continuity rows are (q, div u) alone
  /// (PspgSystem leaves the term out at a free surface, PspgSurface::conservative).
  bool stabilised = true;
};

/// The weakly compressible model's terms of one element, per vertex (FluidDef::model): the
/// lumped mass uses rho[k], and vertex k's continuity row gains beta[k] p_k on the left and
/// rhs[k] on the right, both per unit area (lumped: A/3 each): the linearised
/// (1/(gamma dt)) (ln(1 + p/B) - ln(1 + p^n/B)) about the iterate's pressure. The continuity
/// rows take u^n from (un, vn), in which a sliding wall node has its wall's velocity, not the
/// fluid's slip (PspgSystem::assemble drops the slip from those rows, docs/design.md).
struct ElementCompression {
  std::array<double, 3> rho{};       ///< kg/m^3
  std::array<double, 3> beta{};      ///< 1/(Pa s)
  std::array<double, 3> rhs{};       ///< 1/s
  std::array<double, 3> un{}, vn{};  ///< the continuity's u^n, m/s
};

/// The PSPG parameter of an element of size h_e (m) under q, s.
double pspg_tau(double he, const ElementParams& q);

/// One element's matrix (row-major, 9 x 9) and right-hand side (9).
struct ElementSystem {
  std::array<double, 81> a{};
  std::array<double, 9> b{};
  double area = 0.0;  ///< m^2
  double tau = 0.0;   ///< PSPG parameter, s
};

/// Assembles the element with vertices (x[k], y[k]), m, counter-clockwise, and the velocities
/// (un[k], vn[k]) of t^n, m/s; `compression` null for the incompressible fluid. @pre the
/// element's area is positive.
ElementSystem pspg_element(const std::array<double, 3>& x, const std::array<double, 3>& y,
                           const std::array<double, 3>& un, const std::array<double, 3>& vn,
                           const ElementParams& params,
                           const ElementCompression* compression = nullptr);

/// The element's pressure Laplacian, A (grad N_i . grad N_j), row-major 3 x 3 (dimensionless);
/// vertices (x[k], y[k]), m, counter-clockwise.
std::array<double, 9> pressure_laplacian(const std::array<double, 3>& x,
                                         const std::array<double, 3>& y);

/// The momentum rows of the element only (rows 3a, 3a+1 of A [u; p] - b): the residual at each
/// vertex of the current (u, v, p), N/m. Used for the wall reactions.
std::array<double, 6> momentum_residual(const ElementSystem& e, const std::array<double, 9>& dofs);

}  // namespace gannet::fluid
