#include "cases/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cases/target_registry.hpp"
#include "fluid/mesh.hpp"

namespace gannet::cases {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Minimum distance of a nose lattice point to the nose's arc, multiple of h. At 0.5 no element
/// of the seeded bird exceeds the solver's (1 + omega) h^2/2 refinement threshold (omega = 0.5)
/// at h = R/10 and R/20, so no particle is added at the first step; 0.6 to 0.8 leave gaps there.
constexpr double kArcClearance = 0.5;

/// A body in its own frame: s = distance back from the tip along the axis, t = across it.
/// p = tip - s d + t n, with n = (-d.y, d.x). The shape is a union of convex pieces: boxes
/// [s0, s1] x [-w, w] and disks.
struct Frame {
  Vec2 tip, d, n;
  Vec2 global(double s, double t) const { return tip - s * d + t * n; }
  Vec2 local(Vec2 p) const { return {dot(tip - p, d), dot(p - tip, n)}; }
};

struct LocalBox {
  double s0, s1, w;
};

struct Shape {
  Frame frame;
  std::vector<LocalBox> boxes;
  bool has_disk = false;
  Vec2 disk_center;  // global, m
  double disk_radius = 0.0;
};

Shape shape_of(const BodyDef& b) {
  Shape sh;
  if (b.shape == "rectangle") {
    // The "tip" of a rectangle is the middle of its lower side, its front when moving down.
    sh.frame = {b.center - Vec2{0.0, 0.5 * b.size.y}, {0.0, -1.0}, {1.0, 0.0}};
    sh.boxes.push_back({0.0, b.size.y, 0.5 * b.size.x});
    return sh;
  }
  const double len = norm(b.direction);
  if (!(len > 0.0)) throw std::invalid_argument("body " + b.name + ": zero direction");
  const Vec2 d = (1.0 / len) * b.direction;
  sh.frame = {b.tip, d, {-d.y, d.x}};
  if (b.shape == "bird_flat") {
    sh.boxes.push_back({0.0, b.length, b.radius});
  } else if (b.shape == "bird_hemi") {
    sh.boxes.push_back({b.radius, b.length, b.radius});
    sh.has_disk = true;
    sh.disk_center = sh.frame.global(b.radius, 0.0);
    sh.disk_radius = b.radius;
  } else {
    throw std::invalid_argument("unknown body shape " + b.shape);
  }
  return sh;
}

double distance_to_box(Vec2 p, const Box& b) {
  const double dx = std::max({b.lo.x - p.x, 0.0, p.x - b.hi.x});
  const double dy = std::max({b.lo.y - p.y, 0.0, p.y - b.hi.y});
  return std::hypot(dx, dy);
}

/// Whether the segment [a, b] meets the box (Liang-Barsky clipping).
bool segment_meets_box(Vec2 a, Vec2 b, const Box& box) {
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - box.lo.x, box.hi.x - a.x, a.y - box.lo.y, box.hi.y - a.y};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else if (p[i] < 0.0) {
      t0 = std::max(t0, q[i] / p[i]);
    } else {
      t1 = std::min(t1, q[i] / p[i]);
    }
    if (t0 > t1) return false;
  }
  return true;
}

/// The distance between a box and the segment [a, b], m; 0 when they meet.
double distance_box_segment(const Box& box, Vec2 a, Vec2 b) {
  if (segment_meets_box(a, b, box)) return 0.0;
  double d = std::min(distance_to_box(a, box), distance_to_box(b, box));
  for (Vec2 c : {box.lo, box.hi, Vec2{box.lo.x, box.hi.y}, Vec2{box.hi.x, box.lo.y}})
    d = std::min(d, distance_to_segment(c, a, b));
  return d;
}

Box local_box(const LocalBox& b) {
  return {{b.s0, -b.w}, {b.s1, b.w}};
}

std::vector<Vec2> corners(const Shape& sh, const LocalBox& b) {
  return {sh.frame.global(b.s0, -b.w), sh.frame.global(b.s1, -b.w), sh.frame.global(b.s1, b.w),
          sh.frame.global(b.s0, b.w)};
}

/// The largest dot(p, u) over the shape.
double support(const Shape& sh, Vec2 u) {
  double m = -std::numeric_limits<double>::infinity();
  for (const LocalBox& b : sh.boxes)
    for (Vec2 c : corners(sh, b)) m = std::max(m, dot(c, u));
  if (sh.has_disk) m = std::max(m, dot(sh.disk_center, u) + sh.disk_radius * norm(u));
  return m;
}

}  // namespace

double body_area(const BodyDef& b) {
  if (b.shape == "rectangle") return b.size.x * b.size.y;
  if (b.shape == "bird_flat") return 2.0 * b.radius * b.length;
  if (b.shape == "bird_hemi")
    return 2.0 * b.radius * (b.length - b.radius) + 0.5 * kPi * b.radius * b.radius;
  throw std::invalid_argument("unknown body shape " + b.shape);
}

Box body_box(const BodyDef& b) {
  if (b.shape == "rectangle") return {b.center - 0.5 * b.size, b.center + 0.5 * b.size};
  const Shape sh = shape_of(b);
  return {{-support(sh, {-1.0, 0.0}), -support(sh, {0.0, -1.0})},
          {support(sh, {1.0, 0.0}), support(sh, {0.0, 1.0})}};
}

double body_extent(const BodyDef& b, Vec2 u) {
  if (b.shape == "rectangle") return std::abs(b.size.x * u.x) + std::abs(b.size.y * u.y);
  const Shape sh = shape_of(b);
  return support(sh, u) + support(sh, -1.0 * u);
}

double body_segment_distance(const BodyDef& b, Vec2 a, Vec2 e) {
  const Shape sh = shape_of(b);
  const Vec2 la = sh.frame.local(a), le = sh.frame.local(e);
  double d = std::numeric_limits<double>::infinity();
  for (const LocalBox& box : sh.boxes)
    d = std::min(d, distance_box_segment(local_box(box), la, le));
  if (sh.has_disk)
    d = std::min(d, std::max(0.0, distance_to_segment(sh.disk_center, a, e) - sh.disk_radius));
  return d;
}

bool body_contains(const BodyDef& b, Vec2 p, double tol) {
  const Shape sh = shape_of(b);
  const Vec2 l = sh.frame.local(p);
  for (const LocalBox& box : sh.boxes)
    if (l.x >= box.s0 - tol && l.x <= box.s1 + tol && std::abs(l.y) <= box.w + tol) return true;
  return sh.has_disk && norm(p - sh.disk_center) <= sh.disk_radius + tol;
}

fluid::Particles seed_body(const BodyDef& body, double h) {
  fluid::Particles P;
  if (body.shape == "rectangle") {
    const long nx = std::max(1L, std::lround(body.size.x / h));
    const long ny = std::max(1L, std::lround(body.size.y / h));
    const double x0 = body.center.x - 0.5 * body.size.x, y0 = body.center.y - 0.5 * body.size.y;
    for (long j = 0; j <= ny; ++j)
      for (long i = 0; i <= nx; ++i)
        P.push_back(x0 + body.size.x * static_cast<double>(i) / static_cast<double>(nx),
                    y0 + body.size.y * static_cast<double>(j) / static_cast<double>(ny),
                    body.velocity.x, body.velocity.y);
    return P;
  }
  const Shape sh = shape_of(body);
  const double R = body.radius, L = body.length;
  auto add = [&](double s, double t) {
    const Vec2 p = sh.frame.global(s, t);
    P.push_back(p.x, p.y, body.velocity.x, body.velocity.y);
  };
  // Columns across the axis: an even number, so that t = 0 (the tip) is one of them.
  const long half = std::max(1L, std::lround(R / h));
  const double dt = R / static_cast<double>(half);
  auto column = [&](long j) { return j == half ? 0.0 : static_cast<double>(j - half) * dt; };
  if (body.shape == "bird_flat") {
    const long ns = std::max(1L, std::lround(L / h));
    for (long i = 0; i <= ns; ++i)
      for (long j = 0; j <= 2 * half; ++j)
        add(L * static_cast<double>(i) / static_cast<double>(ns), column(j));
    return P;
  }
  // bird_hemi: the straight part s in [R, L], rows from the nose's diameter to the tail.
  const long ns = std::max(1L, std::lround((L - R) / h));
  const double ds = (L - R) / static_cast<double>(ns);
  for (long i = 0; i <= ns; ++i)
    for (long j = 0; j <= 2 * half; ++j)
      add(i == ns ? L : R + static_cast<double>(i) * ds, column(j));
  // The arc, theta in (-pi/2, pi/2), an even number of segments so that theta = 0 is the tip.
  const long na = 2 * std::max(1L, std::lround(0.5 * kPi * R / h));
  for (long k = 1; k < na; ++k) {
    const double theta = static_cast<double>(k - na / 2) * kPi / static_cast<double>(na);
    add(R - R * std::cos(theta), R * std::sin(theta));
  }
  // The nose's interior: the lattice's rows continued, clear of the arc.
  for (long i = 1; R - static_cast<double>(i) * ds > 0.0; ++i) {
    const double s = R - static_cast<double>(i) * ds;
    for (long j = 1; j < 2 * half; ++j) {
      const double t = column(j);
      if (R - std::hypot(s - R, t) >= kArcClearance * h) add(s, t);
    }
  }
  return P;
}

double alpha_shape_area(const fluid::Particles& particles, double h) {
  const fluid::Mesh mesh =
      fluid::build_mesh(particles.x, particles.y, {}, {}, {}, fluid::MeshParams{h, 1.2, 0.4});
  double area = 0.0;
  for (const auto& tri : mesh.triangles) {
    const auto a = static_cast<std::size_t>(tri[0]), b = static_cast<std::size_t>(tri[1]),
               c = static_cast<std::size_t>(tri[2]);
    area += std::abs(fluid::signed_area(particles.x[a], particles.y[a], particles.x[b],
                                        particles.y[b], particles.x[c], particles.y[c]));
  }
  return area;
}

std::unique_ptr<structure::Target> build_target(const TargetDef& t) {
  const RegisteredTarget* type = find_target_type(t.type);
  if (type == nullptr) throw std::invalid_argument("build_target: unknown target type " + t.type);
  return type->build(t.def);
}

std::unique_ptr<coupling::Simulation> build_simulation(
    const CaseDef& def, std::vector<std::unique_ptr<structure::Target>> extra) {
  const double h = def.fluid.spacing;
  fluid::Particles particles;
  for (const auto& body : def.bodies) {
    const fluid::Particles P = seed_body(body, h);
    for (std::size_t i = 0; i < P.size(); ++i)
      particles.push_back(P.x[i], P.y[i], P.vx[i], P.vy[i]);
  }
  std::vector<std::unique_ptr<structure::Target>> targets;
  for (const auto& t : def.targets) targets.push_back(build_target(t));
  for (auto& t : extra) targets.push_back(std::move(t));
  coupling::CouplingDef coupling;
  const auto scheme = coupling::scheme_from_name(def.coupling.scheme);
  if (!scheme)
    throw std::invalid_argument("build_simulation: unknown coupling scheme " + def.coupling.scheme);
  coupling.scheme = *scheme;
  coupling.dt = def.time.dt.value();
  coupling.end_time = def.time.end.value();
  coupling.max_retries = def.time.max_retries;
  coupling.hold_steps = def.time.hold_steps;
  coupling.omega = def.coupling.omega;
  coupling.tolerance = def.coupling.tolerance;
  coupling.max_iterations = def.coupling.max_iterations;
  coupling.reuse = def.coupling.reuse;
  fluid::FluidDef fluid = def.fluid;
  fluid.nominal_dt = coupling.dt;  // a shorter step keeps the nominal step's rates
  return std::make_unique<coupling::Simulation>(
      coupling, fluid::FluidSolver(fluid, std::move(particles)), std::move(targets));
}

}  // namespace gannet::cases
