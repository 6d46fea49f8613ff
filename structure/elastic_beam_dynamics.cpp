// The elastic beam's dynamics and statics: the assembly of its forces, the residual and the
// Jacobian that IDA integrates, the time step and its checkpoints, and the static solve.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/serial.hpp"
#include "structure/elastic_beam.hpp"

namespace gannet::structure {
namespace be = beam_element;

// ---------------------------------------------------------------------------------------------
// Assembly

double ElasticBeam::assemble_internal(const Configuration& c, std::vector<double>& f,
                                      std::vector<double>* k) const {
  const be::Section section{section_ea_, section_ei_};
  const std::size_t n = kDofs * node_count_;
  double energy = 0.0;
  be::Vector6 fe;
  be::Matrix6 ke;
  for (std::size_t e = 0; e + 1 < node_count_; ++e) {
    energy += be::internal_force(reference(e), c.frame[e], section, fe, k ? &ke : nullptr);
    const std::size_t base = kDofs * e;  // the element's 6 dofs are contiguous
    for (std::size_t i = 0; i < 6; ++i) f[base + i] += fe[i];
    if (k)
      for (std::size_t i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < 6; ++j) (*k)[(base + i) * n + base + j] += ke[6 * i + j];
  }
  return energy;
}

void ElasticBeam::assemble_wall_loads(const Configuration& c, double factor,
                                      std::vector<double>& f) const {
  if (!loaded_) return;
  for (std::size_t k = 0; k < wall_points_.size(); ++k) {
    const Vec2 load{factor * load_x_[k], factor * load_y_[k]};
    if (load.x == 0.0 && load.y == 0.0) continue;
    const WallPoint& w = wall_points_[k];
    const be::PointMap m = be::map_point(c.current[w.element], c.frame[w.element], w.xi, w.offset);
    const std::size_t base = kDofs * w.element;
    for (std::size_t i = 0; i < 6; ++i) f[base + i] += dot(m.dp_dq[i], load);  // G^T f
  }
}

void ElasticBeam::assemble_gravity(double factor, std::vector<double>& f) const {
  // M g with the lumped mass: the loads whose potential is -sum m_i g . x_i.
  for (std::size_t i = 0; i < node_count_; ++i) {
    f[kDofs * i] += factor * mass_[kDofs * i] * def_.gravity.x;
    f[kDofs * i + 1] += factor * mass_[kDofs * i + 1] * def_.gravity.y;
  }
}

void ElasticBeam::assemble_damping(const Configuration& c, const std::vector<double>& qd,
                                   std::vector<double>& f) const {
  // Rayleigh: alpha M q' + beta K_t(q) q', the tangent stiffness of the current configuration, so
  // that rigid rotations are not damped by the stiffness part.
  if (def_.rayleigh_alpha > 0.0)
    for (std::size_t d = 0; d < f.size(); ++d) f[d] += def_.rayleigh_alpha * mass_[d] * qd[d];
  if (def_.rayleigh_beta > 0.0) {
    const be::Section section{section_ea_, section_ei_};
    be::Vector6 fe;
    be::Matrix6 ke;
    for (std::size_t e = 0; e + 1 < node_count_; ++e) {
      be::internal_force(reference(e), c.frame[e], section, fe, &ke);
      const std::size_t base = kDofs * e;
      for (std::size_t i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < 6; ++j)
          f[base + i] += def_.rayleigh_beta * ke[6 * i + j] * qd[base + j];
    }
  }
}

// ---------------------------------------------------------------------------------------------
// IDA

int ElasticBeam::evaluate_residual(const double* y, const double* yp, double* r) const {
  const std::size_t n = unknowns();
  const std::vector<double> q = scatter(y), qd = scatter(y + n);
  const Configuration c = configuration(q);
  std::vector<double> f(kDofs * node_count_, 0.0);  // M v' + C v + f_int - f_ext
  assemble_internal(c, f, nullptr);
  assemble_damping(c, qd, f);
  for (std::size_t d = 0; d < f.size(); ++d) f[d] = -f[d];
  assemble_wall_loads(c, 1.0, f);
  assemble_gravity(1.0, f);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = yp[i] - y[n + i];
    r[n + i] = mass_[free_[i]] * yp[n + i] - f[free_[i]];
    if (!std::isfinite(r[i]) || !std::isfinite(r[n + i]))
      return 1;  // recoverable: IDA cuts the step
  }
  return 0;
}

int ElasticBeam::evaluate_jacobian(double cj, const double* y, double* j) const {
  // dF/dy + cj dF/dy' (column-major):  [cj I, -I; K_t, (cj + alpha) M + beta K_t]. Left out: the
  // wall loads' dependence on the configuration, and d(K_t)/du v in the beta term; IDA's Newton
  // converges with this approximate Jacobian.
  const std::size_t n = unknowns(), size = 2 * n, full = kDofs * node_count_;
  const Configuration c = configuration(scatter(y));
  std::vector<double> f(full, 0.0), k(full * full, 0.0);
  assemble_internal(c, f, &k);
  auto at = [&](std::size_t row, std::size_t col) -> double& { return j[col * size + row]; };
  for (std::size_t i = 0; i < n; ++i) {
    at(i, i) = cj;
    at(i, n + i) = -1.0;
    for (std::size_t l = 0; l < n; ++l) {
      const double kil = k[free_[i] * full + free_[l]];
      at(n + i, l) = kil;
      at(n + i, n + l) = def_.rayleigh_beta * kil;
    }
    at(n + i, n + i) += (cj + def_.rayleigh_alpha) * mass_[free_[i]];
  }
  for (std::size_t e = 0; e < size * size; ++e)
    if (!std::isfinite(j[e])) return 1;
  return 0;
}

std::vector<double> ElasticBeam::consistent_rates(const std::vector<double>& y) const {
  // The mass is diagonal and positive on every unknown, so y' follows from y: u' = v,
  // v' = M^-1 (f_ext - f_int - C v).
  const std::size_t n = unknowns();
  const std::vector<double> q = scatter(y.data()), qd = scatter(y.data() + n);
  const Configuration c = configuration(q);
  std::vector<double> f(kDofs * node_count_, 0.0);
  assemble_internal(c, f, nullptr);
  assemble_damping(c, qd, f);
  for (double& v : f) v = -v;
  assemble_wall_loads(c, 1.0, f);
  assemble_gravity(1.0, f);
  std::vector<double> yp(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    yp[i] = y[n + i];
    yp[n + i] = f[free_[i]] / mass_[free_[i]];
  }
  return yp;
}

void ElasticBeam::advance(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !(t_ + dt > t_))
    throw std::invalid_argument(
        fmt::format("ElasticBeam '{}': advance needs a finite dt > 0 s that moves t = {} "
                    "s, not {}",
                    def_.name, t_, dt));
  try {
    if (restart_) {
      yp_ = consistent_rates(y_);
      integrator().reinit(t_, y_, yp_);
      restart_ = false;
    }
    ida_->advance_to(t_ + dt);
  } catch (const NumericalError& e) {
    restart_ = true;  // the state stays the one before the call
    throw NumericalError(fmt::format("ElasticBeam '{}': {}", def_.name, e.what()));
  }
  y_ = ida_->y();
  yp_ = ida_->yp();
  t_ = ida_->time();
}

void ElasticBeam::save_state() {
  saved_ = Saved{y_, yp_, t_};
  restart_ = true;  // so that advancing from here and from a restore of here are the same
}

void ElasticBeam::restore_state() {
  if (!saved_)
    throw std::logic_error("ElasticBeam '" + def_.name + "': restore_state before any save_state");
  y_ = saved_->y;
  yp_ = saved_->yp;
  t_ = saved_->t;
  restart_ = true;
}

void ElasticBeam::write_state(serial::Writer& out) const {
  const IdaStats ida = ida_stats();
  out("y", y_), out("yp", yp_), out("t", t_);
  out("load_x", load_x_), out("load_y", load_y_), out("loaded", loaded_);
  out("ida_steps", ida.steps), out("ida_residual_evaluations", ida.residual_evaluations);
  out("ida_jacobian_evaluations", ida.jacobian_evaluations);
  out("ida_jacobian_residual_evaluations", ida.jacobian_residual_evaluations);
  out("ida_error_test_failures", ida.error_test_failures);
  out("ida_nonlinear_iterations", ida.nonlinear_iterations);
  out("ida_nonlinear_convergence_failures", ida.nonlinear_convergence_failures);
  out("ida_reinitialisations", ida.reinitialisations);
}

void ElasticBeam::read_state(serial::Reader& in) {
  IdaStats ida;
  in("y", y_), in("yp", yp_), in("t", t_);
  in("load_x", load_x_), in("load_y", load_y_), in("loaded", loaded_);
  in("ida_steps", ida.steps), in("ida_residual_evaluations", ida.residual_evaluations);
  in("ida_jacobian_evaluations", ida.jacobian_evaluations);
  in("ida_jacobian_residual_evaluations", ida.jacobian_residual_evaluations);
  in("ida_error_test_failures", ida.error_test_failures);
  in("ida_nonlinear_iterations", ida.nonlinear_iterations);
  in("ida_nonlinear_convergence_failures", ida.nonlinear_convergence_failures);
  in("ida_reinitialisations", ida.reinitialisations);
  if (y_.size() != 2 * unknowns() || yp_.size() != y_.size())
    in.fail(fmt::format("beam '{}': {} unknowns, not the {} of its definition", def_.name,
                        y_.size(), 2 * unknowns()));
  if (load_x_.size() != wall_points_.size() || load_y_.size() != load_x_.size())
    in.fail(fmt::format("beam '{}': the loads do not match its wall nodes", def_.name));
  if (ida_)
    ida_->set_stats(ida);
  else
    initial_stats_ = ida;
  saved_.reset();
  restart_ = true;  // IDA starts again at t_, as every step does
}

// ---------------------------------------------------------------------------------------------
// Statics

int ElasticBeam::solve_static() {
  const bool determinate =
      def_.start_condition == BeamEnd::clamped || def_.end_condition == BeamEnd::clamped ||
      (def_.start_condition == BeamEnd::pinned && def_.end_condition == BeamEnd::pinned);
  if (!determinate)
    throw std::logic_error("ElasticBeam '" + def_.name +
                           "': solve_static needs a clamped end or two pinned ends; "
                           "these supports leave a rigid motion free");
  const std::size_t n = unknowns(), full = kDofs * node_count_;
  const double force_floor = 1e-14 * (section_ea_ + section_ei_ / (length_ * length_));  // N/m

  // Newton at load factor `factor` from u (free unknowns); returns false unless it converged:
  // the residual below 1e-10 of the forces, or, at round-off, below 1e-6 of them with an
  // increment below 1e-13 of the length (rotations times the length).
  int iterations = 0;
  auto newton = [&](double factor, Eigen::VectorXd& u) {
    for (int it = 0; it < 40; ++it) {
      const Configuration c = configuration(scatter(u.data()));
      std::vector<double> fi(full, 0.0), fe(full, 0.0), k(full * full, 0.0);
      assemble_internal(c, fi, &k);
      assemble_wall_loads(c, factor, fe);
      assemble_gravity(factor, fe);
      Eigen::VectorXd r(n);
      Eigen::MatrixXd kt(n, n);
      double scale = force_floor;
      for (std::size_t i = 0; i < n; ++i) {
        r[static_cast<Eigen::Index>(i)] = fe[free_[i]] - fi[free_[i]];
        scale = std::max({scale, std::abs(fe[free_[i]]), std::abs(fi[free_[i]])});
        for (std::size_t l = 0; l < n; ++l)
          kt(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(l)) =
              k[free_[i] * full + free_[l]];
      }
      if (!r.allFinite()) return false;
      const double residual = r.lpNorm<Eigen::Infinity>();
      if (residual <= 1e-10 * scale) return true;
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(kt);
      const Eigen::VectorXd du = lu.solve(r);
      if (!du.allFinite()) return false;
      u += du;
      ++iterations;
      double step = 0.0;  // m
      for (std::size_t i = 0; i < n; ++i) {
        const double d = std::abs(du[static_cast<Eigen::Index>(i)]);
        if (free_[i] % kDofs == 2 && d > 1.0)
          return false;  // turning an element by a radian: divergence
        step = std::max(step, free_[i] % kDofs == 2 ? d * length_ : d);
      }
      if (residual <= 1e-6 * scale && step <= 1e-13 * length_) return true;
    }
    return false;
  };

  Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(y_.data(), static_cast<Eigen::Index>(n));
  if (!newton(1.0, u)) {
    // Load stepping from the unloaded state, halving a step that fails.
    u.setZero();
    double done = 0.0, step = 0.25;
    while (done < 1.0) {
      const double next = std::min(1.0, done + step);
      Eigen::VectorXd trial = u;
      if (newton(next, trial)) {
        u = trial, done = next, step *= 1.5;
      } else {
        step *= 0.5;
        if (step < 1e-4)
          throw NumericalError(
              fmt::format("ElasticBeam '{}': solve_static did not converge beyond load factor {}",
                          def_.name, done));
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) y_[i] = u[static_cast<Eigen::Index>(i)], y_[n + i] = 0.0;
  yp_ = consistent_rates(y_);
  restart_ = true;
  return iterations;
}

}  // namespace gannet::structure
