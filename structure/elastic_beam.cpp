#include "structure/elastic_beam.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/error.hpp"
#include "structure/outline.hpp"

namespace gannet::structure {
namespace be = beam_element;
namespace {

constexpr std::size_t kDofs = 3;  // u, w, theta per node

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

}  // namespace

std::string_view to_string(BeamEnd end) {
  switch (end) {
    case BeamEnd::clamped:
      return "clamped";
    case BeamEnd::pinned:
      return "pinned";
    case BeamEnd::free:
      return "free";
  }
  return "unknown";
}

std::optional<BeamEnd> beam_end_from_string(std::string_view text) {
  for (BeamEnd e : {BeamEnd::clamped, BeamEnd::pinned, BeamEnd::free})
    if (text == to_string(e)) return e;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Setup

std::optional<DefProblem> check(const ElasticBeamDef& d) {
  auto bad = [](std::string field, std::string problem, std::string fix) {
    return DefProblem{std::move(field), std::move(problem), std::move(fix)};
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto nonnegative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (d.name.empty()) return bad("name", "must be non-empty", "Give the beam a name");
  if (!finite(d.start)) return bad("start", fmt::format("must be finite, not [{}, {}] m", d.start.x, d.start.y), "Give start in m");
  if (!finite(d.end)) return bad("end", fmt::format("must be finite, not [{}, {}] m", d.end.x, d.end.y), "Give end in m");
  const double len = norm(d.end - d.start);
  if (!(len > 0.0)) return bad("end", "is the same point as start", "Give the beam two distinct ends");
  if (!positive(d.thickness))
    return bad("thickness", fmt::format("must be a finite number > 0 m, not {}", d.thickness),
               "Give the beam's thickness, normal to start -> end, e.g. thickness = 0.00635");
  if (!(d.thickness < len))
    return bad("thickness", fmt::format("must be below the beam's length {} m (start to end), not {}", len, d.thickness),
               "Give the beam's thickness, normal to start -> end, e.g. thickness = 0.00635");
  if (!positive(d.density))
    return bad("density", fmt::format("must be a finite number > 0 kg/m^3, not {}", d.density), "Set e.g. density = 2700.0");
  if (!positive(d.youngs_modulus))
    return bad("youngs_modulus", fmt::format("must be a finite number > 0 Pa, not {}", d.youngs_modulus),
               "Set e.g. youngs_modulus = 69.0e9");
  if (!(d.poisson_ratio > -1.0 && d.poisson_ratio < 0.5))
    return bad("poisson_ratio", fmt::format("must be in (-1, 0.5), not {}", d.poisson_ratio), "Set e.g. poisson_ratio = 0.3");
  if (d.elements < 1) return bad("elements", fmt::format("must be >= 1, not {}", d.elements), "Set e.g. elements = 20");
  if (d.elements < 2 && d.start_condition == BeamEnd::clamped && d.end_condition == BeamEnd::clamped)
    return bad("elements", "must be >= 2 for a beam clamped at both ends (one element has no free dof)",
               "Set e.g. elements = 20");
  if (!nonnegative(d.rayleigh_alpha))
    return bad("rayleigh_alpha", fmt::format("must be a finite number >= 0 1/s, not {}", d.rayleigh_alpha),
               "Set e.g. rayleigh_alpha = 0.0");
  if (!nonnegative(d.rayleigh_beta))
    return bad("rayleigh_beta", fmt::format("must be a finite number >= 0 s, not {}", d.rayleigh_beta),
               "Set e.g. rayleigh_beta = 1.0e-5");
  if (!positive(d.node_spacing))
    return bad("node_spacing", fmt::format("must be a finite number > 0 m, not {}", d.node_spacing),
               "Set node_spacing in m, e.g. node_spacing = 1.0e-3");
  if (!(d.node_spacing <= len))
    return bad("node_spacing", fmt::format("{} m must not exceed the beam's length {} m", d.node_spacing, len),
               "Reduce node_spacing (it defaults to the fluid spacing h)");
  if (!finite(d.gravity))
    return bad("gravity", fmt::format("must be finite, not [{}, {}] m/s^2", d.gravity.x, d.gravity.y),
               "Give gravity as [gx, gy] in m/s^2");
  if (auto problem = check_monitors(d.monitors)) return problem;
  if (!(d.relative_tolerance > 0.0 && d.relative_tolerance < 1.0))
    return bad("relative_tolerance", fmt::format("must be in (0, 1), not {}", d.relative_tolerance), "Use e.g. 1e-6");
  if (!positive(d.absolute_tolerance))
    return bad("absolute_tolerance", fmt::format("must be a finite number > 0 m, not {}", d.absolute_tolerance),
               "Use e.g. 1e-9");
  if (d.max_steps < 1) return bad("max_steps", fmt::format("must be >= 1, not {}", d.max_steps), "Use e.g. 100000");
  if (d.max_order < 1 || d.max_order > 5)
    return bad("max_order", fmt::format("must be in [1, 5], not {}", d.max_order), "Use e.g. 2");
  return std::nullopt;
}

ElasticBeam::ElasticBeam(const ElasticBeamDef& def) : def_(def) {
  if (const auto problem = check(def)) throw_invalid("ElasticBeam '" + def.name + "'", *problem);
  length_ = norm(def.end - def.start);
  axis_ = (1.0 / length_) * (def.end - def.start);
  element_length_ = length_ / def.elements;
  const double modulus = def.plane_strain
                             ? def.youngs_modulus / (1.0 - def.poisson_ratio * def.poisson_ratio)
                             : def.youngs_modulus;
  const double area = def.thickness;                                            // m^2/m
  const double inertia = def.thickness * def.thickness * def.thickness / 12.0;  // m^4/m
  section_ea_ = modulus * area;
  section_ei_ = modulus * inertia;
  mass_per_length_ = def.density * area;
  node_count_ = static_cast<std::size_t>(def.elements) + 1;
  setup_dofs();
  setup_wall();
  setup_monitors();
  y_.assign(2 * unknowns(), 0.0);
  yp_.assign(2 * unknowns(), 0.0);
  setup_integrator();
}

ElasticBeam::~ElasticBeam() = default;

void ElasticBeam::setup_dofs() {
  // Lumped mass: rho A times each node's tributary length on u and w, and the section's rotary
  // inertia rho I times it on theta. A diagonal, isotropic mass stays M u'' under any rotation,
  // with no gyroscopic terms, and its rotation modes are no stiffer for a thinner beam.
  const double inertia = def_.thickness * def_.thickness * def_.thickness / 12.0;
  mass_.assign(kDofs * node_count_, 0.0);
  for (std::size_t i = 0; i < node_count_; ++i) {
    const double tributary = (i == 0 || i + 1 == node_count_ ? 0.5 : 1.0) * element_length_;
    mass_[kDofs * i] = mass_[kDofs * i + 1] = mass_per_length_ * tributary;
    mass_[kDofs * i + 2] = def_.density * inertia * tributary;
  }
  unknown_of_.assign(kDofs * node_count_, 0);
  auto hold = [&](std::size_t node, BeamEnd condition) {
    if (condition == BeamEnd::free) return;
    unknown_of_[kDofs * node] = unknown_of_[kDofs * node + 1] = -1;
    if (condition == BeamEnd::clamped) unknown_of_[kDofs * node + 2] = -1;
  };
  hold(0, def_.start_condition);
  hold(node_count_ - 1, def_.end_condition);
  free_.clear();
  for (std::size_t d = 0; d < unknown_of_.size(); ++d)
    if (unknown_of_[d] >= 0) unknown_of_[d] = static_cast<long>(free_.size()), free_.push_back(d);
  if (free_.empty())
    throw std::invalid_argument("ElasticBeam '" + def_.name + "': elements leaves no free dof");
}

void ElasticBeam::setup_wall() {
  // Clockwise: the upper face start -> end, the end face down, the lower face back, the start
  // face up. Each face is cut into segments of about node_spacing; corners are nodes, once.
  const double h = def_.thickness;
  const std::size_t last = static_cast<std::size_t>(def_.elements) - 1;
  upper_count_ = static_cast<std::size_t>(std::max(1L, std::lround(length_ / def_.node_spacing)));
  end_count_ = static_cast<std::size_t>(std::max(1L, std::lround(h / def_.node_spacing)));
  auto on_axis = [&](double s, double offset) {
    const AxisPoint a = axis_point(s);
    wall_points_.push_back({a.element, a.xi, offset});
  };
  const double nu = static_cast<double>(upper_count_), ne = static_cast<double>(end_count_);
  for (std::size_t k = 0; k < upper_count_; ++k)
    on_axis(length_ * (static_cast<double>(k) / nu), 0.5 * h);
  for (std::size_t k = 0; k < end_count_; ++k)
    wall_points_.push_back({last, 1.0, h * (0.5 - static_cast<double>(k) / ne)});
  for (std::size_t k = 0; k < upper_count_; ++k)
    on_axis(length_ * (1.0 - static_cast<double>(k) / nu), -0.5 * h);
  for (std::size_t k = 0; k < end_count_; ++k)
    wall_points_.push_back({0, 0.0, h * (static_cast<double>(k) / ne - 0.5)});
  load_x_.assign(wall_points_.size(), 0.0);
  load_y_.assign(wall_points_.size(), 0.0);
}

void ElasticBeam::setup_monitors() {
  for (const MonitorDef& m : def_.monitors) {
    const double s = std::clamp(dot(m.at - def_.start, axis_), 0.0, length_);
    monitor_arc_.push_back(s);
    monitor_points_.push_back(axis_point(s));
  }
}

void ElasticBeam::setup_integrator() {
  // Tolerances per unknown: atol on displacements (m), atol / L on rotations (rad), and both
  // times omega_ref = sqrt(EI / (rho A L^4)), the first bending mode's scale, on their rates.
  const std::size_t n = unknowns();
  const double omega = std::sqrt(section_ei_ / (mass_per_length_ * std::pow(length_, 4)));
  IdaSettings settings;
  settings.relative_tolerance = def_.relative_tolerance;
  settings.max_steps = def_.max_steps;
  settings.max_order = def_.max_order;
  settings.absolute_tolerances.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a =
        free_[i] % kDofs == 2 ? def_.absolute_tolerance / length_ : def_.absolute_tolerance;
    settings.absolute_tolerances[i] = a;
    settings.absolute_tolerances[n + i] = a * omega;
  }
  ida_ = std::make_unique<IdaIntegrator>(
      2 * n,
      [this](double, const double* y, const double* yp, double* r) {
        return evaluate_residual(y, yp, r);
      },
      [this](double, double cj, const double* y, const double*, double* j) {
        return evaluate_jacobian(cj, y, j);
      },
      settings, t_, y_, consistent_rates(y_));
}

ElasticBeam::AxisPoint ElasticBeam::axis_point(double s) const {
  const double x = s / element_length_;
  const auto e = static_cast<std::size_t>(
      std::clamp(std::floor(x), 0.0, static_cast<double>(def_.elements - 1)));
  return {e, std::clamp(x - static_cast<double>(e), 0.0, 1.0)};
}

// ---------------------------------------------------------------------------------------------
// State

std::vector<double> ElasticBeam::scatter(const double* unknowns_values) const {
  std::vector<double> full(kDofs * node_count_, 0.0);
  for (std::size_t i = 0; i < free_.size(); ++i) full[free_[i]] = unknowns_values[i];
  return full;
}

void ElasticBeam::gather(const std::vector<double>& full, double* unknowns_values) const {
  for (std::size_t i = 0; i < free_.size(); ++i) unknowns_values[i] = full[free_[i]];
}

Vec2 ElasticBeam::node_reference(std::size_t i) const {
  if (i + 1 == node_count_) return def_.end;
  return def_.start + (element_length_ * static_cast<double>(i)) * axis_;
}

be::Reference ElasticBeam::reference(std::size_t e) const {
  return {node_reference(e), axis_, element_length_};
}

ElasticBeam::Configuration ElasticBeam::configuration(const std::vector<double>& q) const {
  Configuration c;
  const std::size_t elements = node_count_ - 1;
  c.current.resize(elements);
  c.frame.resize(elements);
  for (std::size_t e = 0; e < elements; ++e) {
    const std::size_t a = kDofs * e, b = kDofs * (e + 1);
    be::Current& cur = c.current[e];
    cur.x1 = node_reference(e) + Vec2{q[a], q[a + 1]};
    cur.x2 = node_reference(e + 1) + Vec2{q[b], q[b + 1]};
    cur.relative = Vec2{q[b] - q[a], q[b + 1] - q[a + 1]};
    cur.theta1 = q[a + 2];
    cur.theta2 = q[b + 2];
    c.frame[e] = be::frame_of(reference(e), cur);
  }
  return c;
}

std::vector<double> ElasticBeam::displacements() const {
  return scatter(y_.data());
}
std::vector<double> ElasticBeam::rates() const {
  return scatter(y_.data() + unknowns());
}

void ElasticBeam::set_state(const std::vector<double>& u, const std::vector<double>& v) {
  const std::size_t n = kDofs * node_count_;
  if (u.size() != n || v.size() != n)
    throw std::invalid_argument(
        fmt::format("ElasticBeam '{}': set_state needs {} displacements and {} rates (3 "
                    "per node), not {} and {}",
                    def_.name, n, n, u.size(), v.size()));
  for (std::size_t d = 0; d < n; ++d) {
    if (!std::isfinite(u[d]) || !std::isfinite(v[d]))
      throw std::invalid_argument(
          fmt::format("ElasticBeam '{}': set_state: dof {} is not finite", def_.name, d));
    if (unknown_of_[d] < 0 && (u[d] != 0.0 || v[d] != 0.0))
      throw std::invalid_argument(
          fmt::format("ElasticBeam '{}': set_state: dof {} (node {}) is held by a support "
                      "and must be 0",
                      def_.name, d, d / kDofs));
  }
  gather(u, y_.data());
  gather(v, y_.data() + unknowns());
  yp_ = consistent_rates(y_);
  restart_ = true;
}

Vec2 ElasticBeam::node_displacement(std::size_t i) const {
  if (i >= node_count_)
    throw std::invalid_argument(fmt::format("ElasticBeam '{}': no node {}", def_.name, i));
  const std::vector<double> q = displacements();
  return {q[kDofs * i], q[kDofs * i + 1]};
}

double ElasticBeam::node_rotation(std::size_t i) const {
  if (i >= node_count_)
    throw std::invalid_argument(fmt::format("ElasticBeam '{}': no node {}", def_.name, i));
  return displacements()[kDofs * i + 2];
}

Vec2 ElasticBeam::axis_position(double s) const {
  if (!(s >= 0.0 && s <= length_))
    throw std::invalid_argument(fmt::format(
        "ElasticBeam '{}': arc length {} m is outside [0, {}] m", def_.name, s, length_));
  const AxisPoint a = axis_point(s);
  const Configuration c = configuration(displacements());
  return be::map_point(c.current[a.element], c.frame[a.element], a.xi, 0.0).position;
}

Vec2 ElasticBeam::axis_displacement(double s) const {
  return axis_position(s) - (def_.start + s * axis_);
}

Vec2 ElasticBeam::monitor_displacement(std::size_t k) const {
  if (k >= monitor_arc_.size())
    throw std::invalid_argument(fmt::format("ElasticBeam '{}': no monitor {}", def_.name, k));
  return axis_displacement(monitor_arc_[k]);
}

double ElasticBeam::monitor_arc_length(std::size_t k) const {
  if (k >= monitor_arc_.size())
    throw std::invalid_argument(fmt::format("ElasticBeam '{}': no monitor {}", def_.name, k));
  return monitor_arc_[k];
}

double ElasticBeam::kinetic_energy() const {
  const std::size_t n = unknowns();
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) e += 0.5 * mass_[free_[i]] * y_[n + i] * y_[n + i];
  return e;
}

double ElasticBeam::strain_energy() const {
  std::vector<double> f(kDofs * node_count_, 0.0);
  return assemble_internal(configuration(displacements()), f, nullptr);
}

IdaStats ElasticBeam::ida_stats() const {
  return ida_->stats();
}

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
      ida_->reinit(t_, y_, yp_);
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

// ---------------------------------------------------------------------------------------------
// The wall

WallGeometry ElasticBeam::wall() const {
  const std::vector<double> q = displacements(), qd = rates();
  const Configuration c = configuration(q);
  WallGeometry w;
  const std::size_t count = wall_points_.size();
  w.x.resize(count), w.y.resize(count), w.vx.resize(count), w.vy.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const WallPoint& p = wall_points_[k];
    const be::PointMap m = be::map_point(c.current[p.element], c.frame[p.element], p.xi, p.offset);
    Vec2 v{0.0, 0.0};
    for (std::size_t i = 0; i < 6; ++i) v = v + qd[kDofs * p.element + i] * m.dp_dq[i];
    w.x[k] = m.position.x, w.y[k] = m.position.y, w.vx[k] = v.x, w.vy[k] = v.y;
  }
  w.closed = true;
  return w;
}

std::vector<std::size_t> ElasticBeam::wall_nodes_on(BeamFace face) const {
  const std::size_t count = wall_points_.size();
  std::size_t first = 0, segments = upper_count_;
  switch (face) {
    case BeamFace::upper:
      first = 0, segments = upper_count_;
      break;
    case BeamFace::end:
      first = upper_count_, segments = end_count_;
      break;
    case BeamFace::lower:
      first = upper_count_ + end_count_, segments = upper_count_;
      break;
    case BeamFace::start:
      first = 2 * upper_count_ + end_count_, segments = end_count_;
      break;
  }
  std::vector<std::size_t> nodes;
  for (std::size_t k = 0; k <= segments; ++k) nodes.push_back((first + k) % count);
  return nodes;
}

void ElasticBeam::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  const std::size_t count = wall_points_.size();
  if (fx.size() != count || fy.size() != count)
    throw std::invalid_argument(
        fmt::format("ElasticBeam '{}': set_loads needs one load per wall node ({}), not {} "
                    "and {}",
                    def_.name, count, fx.size(), fy.size()));
  for (std::size_t k = 0; k < count; ++k)
    if (!std::isfinite(fx[k]) || !std::isfinite(fy[k]))
      throw NumericalError(
          fmt::format("ElasticBeam '{}': set_loads: the load at wall node {} is not finite ({}, {} "
                      "N/m)",
                      def_.name, k, fx[k], fy[k]));
  load_x_ = fx;
  load_y_ = fy;
  loaded_ = std::any_of(fx.begin(), fx.end(), [](double v) { return v != 0.0; }) ||
            std::any_of(fy.begin(), fy.end(), [](double v) { return v != 0.0; });
  restart_ = true;  // the forcing jumps: IDA restarts rather than carry a history across it
}

Vec2 ElasticBeam::total_wall_force() const {
  Vec2 total{0.0, 0.0};
  for (std::size_t k = 0; k < load_x_.size(); ++k) total = total + Vec2{load_x_[k], load_y_[k]};
  return total;
}

double ElasticBeam::total_wall_moment(Vec2 about) const {
  const WallGeometry w = wall();
  double total = 0.0;
  for (std::size_t k = 0; k < load_x_.size(); ++k)
    total += cross(Vec2{w.x[k], w.y[k]} - about, Vec2{load_x_[k], load_y_[k]});
  return total;
}

std::vector<double> ElasticBeam::nodal_wall_loads() const {
  std::vector<double> f(kDofs * node_count_, 0.0);
  assemble_wall_loads(configuration(displacements()), 1.0, f);
  return f;
}

Vec2 ElasticBeam::total_nodal_force() const {
  const std::vector<double> f = nodal_wall_loads();
  Vec2 total{0.0, 0.0};
  for (std::size_t i = 0; i < node_count_; ++i)
    total = total + Vec2{f[kDofs * i], f[kDofs * i + 1]};
  return total;
}

double ElasticBeam::total_nodal_moment(Vec2 about) const {
  const std::vector<double> f = nodal_wall_loads(), q = displacements();
  double total = 0.0;
  for (std::size_t i = 0; i < node_count_; ++i) {
    const Vec2 x = node_reference(i) + Vec2{q[kDofs * i], q[kDofs * i + 1]};
    total += cross(x - about, Vec2{f[kDofs * i], f[kDofs * i + 1]}) + f[kDofs * i + 2];
  }
  return total;
}

std::size_t ElasticBeam::recover_penetration(const std::vector<double>& /*x0*/,
                                             const std::vector<double>& /*y0*/,
                                             std::vector<double>& x, std::vector<double>& y,
                                             double clearance) const {
  if (!(clearance >= 0.0) || !std::isfinite(clearance))
    throw std::invalid_argument(
        fmt::format("ElasticBeam '{}': clearance must be a finite number >= 0 m, not {}", def_.name,
                    clearance));
  if (x.size() != y.size())
    throw std::invalid_argument("ElasticBeam '" + def_.name +
                                "': recover_penetration needs as many x as y");
  const WallGeometry w = wall();
  return Outline(w.x, w.y, true).push_out_inside(x, y, clearance);
}

std::vector<Reported> ElasticBeam::report() const {
  const Vec2 force = total_wall_force();
  std::vector<Reported> r{{"fx", force.x}, {"fy", force.y}};
  for (std::size_t k = 0; k < monitor_arc_.size(); ++k) {
    const Vec2 u = monitor_displacement(k);
    r.push_back({def_.monitors[k].name + ".ux", u.x});
    r.push_back({def_.monitors[k].name + ".uy", u.y});
  }
  r.push_back({"kinetic_energy", kinetic_energy()});
  r.push_back({"strain_energy", strain_energy()});
  // IDA's own step control, logged: cumulative counts since the start of the run.
  const IdaStats stats = ida_stats();
  r.push_back({"ida_steps", static_cast<double>(stats.steps)});
  r.push_back({"ida_error_test_failures", static_cast<double>(stats.error_test_failures)});
  r.push_back({"ida_newton_failures", static_cast<double>(stats.nonlinear_convergence_failures)});
  return r;
}

}  // namespace gannet::structure
