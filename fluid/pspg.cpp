#include "fluid/pspg.hpp"

#include <cmath>
#include <numbers>

namespace gannet::fluid {

double pspg_tau(double he, const ElementParams& q) {
  if (q.tau_form == PspgTau::paper) return he / (2.0 * q.scaling_velocity);
  const double nu = q.viscosity / q.density;
  const double t = 2.0 / q.dt, u = 2.0 * q.scaling_velocity / he, v = 4.0 * nu / (he * he);
  return 1.0 / std::sqrt(t * t + u * u + v * v);
}

namespace {

// The shape functions' gradients, dN_i/dx = b[i] and dN_i/dy = c[i], 1/m; returns twice the
// area, m^2.
double shape_gradients(const std::array<double, 3>& x, const std::array<double, 3>& y,
                       std::array<double, 3>& b, std::array<double, 3>& c) {
  const double twice_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    b[i] = (y[j] - y[k]) / twice_area;
    c[i] = (x[k] - x[j]) / twice_area;
  }
  return twice_area;
}

}  // namespace

ElementSystem pspg_element(const std::array<double, 3>& x, const std::array<double, 3>& y,
                           const std::array<double, 3>& un, const std::array<double, 3>& vn,
                           const ElementParams& q, const ElementCompression* compression) {
  ElementSystem e;
  std::array<double, 3> b, c;
  const double A = 0.5 * shape_gradients(x, y, b, c);
  const double he = 2.0 * std::sqrt(A / std::numbers::pi);
  const double tau = pspg_tau(he, q);
  const double tau_c = q.stabilised ? tau : 0.0;  // the continuity rows' tau
  const double mass = q.density * A / 3.0;        // lumped, per node
  const double mu = q.viscosity;
  e.area = A;
  e.tau = tau;

  auto at = [&e](int row, int col) -> double& { return e.a[9 * row + col]; };
  // Loop invariants, named so that the compiler need not recompute them (stores into e.a might
  // alias q); each is the same operation as written in place, so the values are unchanged.
  const double mass_dt = mass / q.dt, mu_area = mu * A, third = A / 3.0;
  const double tau_dt = tau_c / q.dt, tau_rho_area = tau_c / q.density * A;
  for (int i = 0; i < 3; ++i) {
    const int ui = 3 * i, vi = ui + 1, pi = ui + 2;
    const double mass_i = compression ? compression->rho[i] * A / 3.0 : mass;
    const double mass_dt_i = compression ? mass_i / q.dt : mass_dt;
    at(ui, ui) += mass_dt_i;
    at(vi, vi) += mass_dt_i;
    e.b[ui] += mass_i * (un[i] / q.dt + q.gx);
    e.b[vi] += mass_i * (vn[i] / q.dt + q.gy);
    if (compression) {
      at(pi, pi) += third * compression->beta[i];
      e.b[pi] += third * compression->rhs[i];
    }
    double sum_u = 0.0;  // (tau/dt)(grad N_i, u^n) + tau (grad N_i, g), continuity right side
    double div_n = 0.0;  // (N_i, div u^n)
    for (int j = 0; j < 3; ++j) {
      const int uj = 3 * j, vj = uj + 1, pj = uj + 2;
      // 2 mu (eps(w), eps(u))
      at(ui, uj) += mu_area * (2.0 * b[i] * b[j] + c[i] * c[j]);
      at(ui, vj) += mu_area * (c[i] * b[j]);
      at(vi, uj) += mu_area * (b[i] * c[j]);
      at(vi, vj) += mu_area * (b[i] * b[j] + 2.0 * c[i] * c[j]);
      // -(div w, p)
      at(ui, pj) -= third * b[i];
      at(vi, pj) -= third * c[i];
      // (q, div u) + (tau/dt)(grad q, u)
      at(pi, uj) += third * (b[j] + tau_dt * b[i]);
      at(pi, vj) += third * (c[j] + tau_dt * c[i]);
      // (tau/rho)(grad q, grad p)
      at(pi, pj) += tau_rho_area * (b[i] * b[j] + c[i] * c[j]);
      // The continuity's u^n: a sliding wall node's own, for the weakly compressible fluid
      // (ElementCompression::un).
      const double cu = compression ? compression->un[j] : un[j];
      const double cv = compression ? compression->vn[j] : vn[j];
      sum_u += b[i] * cu + c[i] * cv;
      div_n += b[j] * cu + c[j] * cv;
    }
    e.b[pi] += tau_dt * A / 3.0 * sum_u + tau_c * A * (b[i] * q.gx + c[i] * q.gy);
    if (q.divergence_removed < 1.0) e.b[pi] += (1.0 - q.divergence_removed) * third * div_n;
  }
  return e;
}

std::array<double, 9> pressure_laplacian(const std::array<double, 3>& x,
                                         const std::array<double, 3>& y) {
  std::array<double, 3> b, c;
  const double A = 0.5 * shape_gradients(x, y, b, c);
  std::array<double, 9> l{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) l[3 * i + j] = A * (b[i] * b[j] + c[i] * c[j]);
  return l;
}

std::array<double, 6> momentum_residual(const ElementSystem& e, const std::array<double, 9>& dofs) {
  std::array<double, 6> r{};
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 2; ++d) {
      const int row = 3 * a + d;
      double s = -e.b[row];
      for (int col = 0; col < 9; ++col) s += e.a[9 * row + col] * dofs[col];
      r[2 * a + d] = s;
    }
  return r;
}

}  // namespace gannet::fluid
