#include "structure/elastic_beam.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/error.hpp"
#include "structure/outline.hpp"

namespace gannet::structure {
namespace be = beam_element;
namespace {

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
  if (!finite(d.start))
    return bad("start", fmt::format("must be finite, not [{}, {}] m", d.start.x, d.start.y),
               "Give start in m");
  if (!finite(d.end))
    return bad("end", fmt::format("must be finite, not [{}, {}] m", d.end.x, d.end.y),
               "Give end in m");
  const double len = norm(d.end - d.start);
  if (!(len > 0.0))
    return bad("end", "is the same point as start", "Give the beam two distinct ends");
  if (!positive(d.thickness))
    return bad("thickness", fmt::format("must be a finite number > 0 m, not {}", d.thickness),
               "Give the beam's thickness, normal to start -> end, e.g. thickness = 0.00635");
  if (!(d.thickness < len))
    return bad("thickness",
               fmt::format("must be below the beam's length {} m (start to end), not {}", len,
                           d.thickness),
               "Give the beam's thickness, normal to start -> end, e.g. thickness = 0.00635");
  if (!positive(d.density))
    return bad("density", fmt::format("must be a finite number > 0 kg/m^3, not {}", d.density),
               "Set e.g. density = 2700.0");
  if (!positive(d.youngs_modulus))
    return bad("youngs_modulus",
               fmt::format("must be a finite number > 0 Pa, not {}", d.youngs_modulus),
               "Set e.g. youngs_modulus = 69.0e9");
  if (!(d.poisson_ratio > -1.0 && d.poisson_ratio < 0.5))
    return bad("poisson_ratio", fmt::format("must be in (-1, 0.5), not {}", d.poisson_ratio),
               "Set e.g. poisson_ratio = 0.3");
  if (d.elements < 1 || d.elements > kMaxElements)
    return bad("elements", fmt::format("must be in [1, {}], not {}", kMaxElements, d.elements),
               "Set e.g. elements = 20; IDA's dense Jacobian holds (6 (elements + 1))^2 numbers, "
               "and 40 elements take about 1 s per coupling iteration");
  if (d.elements < 2 && d.start_condition == BeamEnd::clamped &&
      d.end_condition == BeamEnd::clamped)
    return bad("elements",
               "must be >= 2 for a beam clamped at both ends (one element has no free dof)",
               "Set e.g. elements = 20");
  if (!nonnegative(d.rayleigh_alpha))
    return bad("rayleigh_alpha",
               fmt::format("must be a finite number >= 0 1/s, not {}", d.rayleigh_alpha),
               "Set e.g. rayleigh_alpha = 0.0");
  if (!nonnegative(d.rayleigh_beta))
    return bad("rayleigh_beta",
               fmt::format("must be a finite number >= 0 s, not {}", d.rayleigh_beta),
               "Set e.g. rayleigh_beta = 1.0e-5");
  if (!positive(d.node_spacing))
    return bad("node_spacing", fmt::format("must be a finite number > 0 m, not {}", d.node_spacing),
               "Set node_spacing in m, e.g. node_spacing = 1.0e-3");
  if (!(d.node_spacing <= len))
    return bad("node_spacing",
               fmt::format("{} m must not exceed the beam's length {} m", d.node_spacing, len),
               "Reduce node_spacing (it defaults to the fluid spacing h)");
  if (2.0 * (len + d.thickness) / d.node_spacing > kMaxWallNodes)
    return bad("node_spacing",
               fmt::format("{} m gives more than {:g} wall nodes on the beam's outline of {} m",
                           d.node_spacing, kMaxWallNodes, 2.0 * (len + d.thickness)),
               "Increase node_spacing (it defaults to the fluid spacing h)");
  if (!finite(d.gravity))
    return bad("gravity",
               fmt::format("must be finite, not [{}, {}] m/s^2", d.gravity.x, d.gravity.y),
               "Give gravity as [gx, gy] in m/s^2");
  if (auto problem = check_monitors(d.monitors)) return problem;
  if (!(d.relative_tolerance > 0.0 && d.relative_tolerance < 1.0))
    return bad("relative_tolerance", fmt::format("must be in (0, 1), not {}", d.relative_tolerance),
               "Use e.g. 1e-6");
  if (!positive(d.absolute_tolerance))
    return bad("absolute_tolerance",
               fmt::format("must be a finite number > 0 m, not {}", d.absolute_tolerance),
               "Use e.g. 1e-9");
  if (d.max_steps < 1)
    return bad("max_steps", fmt::format("must be >= 1, not {}", d.max_steps), "Use e.g. 100000");
  if (d.max_order < 1 || d.max_order > 5)
    return bad("max_order", fmt::format("must be in [1, 5], not {}", d.max_order), "Use e.g. 2");
  return std::nullopt;
}

double ida_memory_estimate(const ElasticBeamDef& def) {
  const double unknowns = 2.0 * 3.0 * (static_cast<double>(def.elements) + 1.0);
  return 2.0 * 8.0 * unknowns * unknowns;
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
  // IDA (its dense Jacobian holds (2 unknowns)^2 doubles) is set up by the first advance(), so
  // that a beam built for its geometry alone (the case's checks) costs no more than its nodes.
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

IdaIntegrator& ElasticBeam::integrator() {
  if (!ida_) {
    setup_integrator();
    ida_->set_stats(initial_stats_);
  }
  return *ida_;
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
  return ida_ ? ida_->stats() : initial_stats_;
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
