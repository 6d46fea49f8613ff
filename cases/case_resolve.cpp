// resolve_case and target_outline (case_reader.hpp): a case as read, its "auto" values filled in
// (the domain box, the scaling velocity, dt, the end time, the checkpoint interval) from its
// bodies and its targets' walls at rest, and its bodies and probes checked against those walls.

#include "cases/case_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cases/case_checks.hpp"
#include "cases/scenario.hpp"
#include "cases/target_registry.hpp"

namespace gannet::cases {
namespace {

using structure::Outline;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Outline> outlines_of(const CaseDef& def) {
  std::vector<Outline> out;
  for (const TargetDef& t : def.targets) out.push_back(target_outline(t));
  return out;
}

/// The distance between a body and a target's outline, m; 0 when they meet or the body lies
/// inside a closed outline.
double body_outline_distance(const BodyDef& b, const Outline& o) {
  if (o.contains(b.shape == "rectangle" ? b.center : b.tip)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0; i < o.segments(); ++i)
    d = std::min(d, body_segment_distance(b, o.a(i), o.b(i)));
  return d;
}

/// The gap between a body and the nearest target, m; 0 when there is no target.
double gap_to_targets(const BodyDef& b, const std::vector<Outline>& outlines) {
  if (outlines.empty()) return 0.0;
  double gap = kInf;
  for (const Outline& o : outlines) gap = std::min(gap, body_outline_distance(b, o));
  return gap;
}

std::string key_of(const BodyDef& b) {
  return "body." + b.name;
}

void check_bodies(const CaseDef& def, const std::vector<Outline>& outlines) {
  const double h = def.fluid.spacing;
  for (const BodyDef& b : def.bodies) {
    if (b.shape == "rectangle" && (b.size.x < h || b.size.y < h))
      throw InputError(
          b.where, key_of(b),
          fmt::format("is empty: its size [{}, {}] m has a side under the spacing h = {} m, "
                      "so it holds no particle",
                      b.size.x, b.size.y, h),
          "Make both sides of size at least one spacing, or reduce fluid.spacing");
    if (b.shape != "rectangle" && (b.radius < h || b.length < 2.0 * h))
      throw InputError(
          b.where, key_of(b),
          fmt::format("is too small for the spacing h = {} m: radius {} m must be at least h "
                      "and length {} m at least 2 h",
                      h, b.radius, b.length),
          "Enlarge radius and length, or reduce fluid.spacing");
    for (std::size_t k = 0; k < def.targets.size(); ++k) {
      const TargetDef& t = def.targets[k];
      const double d = body_outline_distance(b, outlines[k]);
      if (d < 0.5 * h)
        throw InputError(
            b.where, key_of(b),
            fmt::format("overlaps target '{}': its gap to the wall is {:.4g} m, under half "
                        "a spacing ({} m)",
                        t.name, d, 0.5 * h),
            fmt::format("Move the body (its {}) so that it clears the target by at least half "
                        "a spacing, e.g. one spacing",
                        b.shape == "rectangle" ? "center" : "tip"));
    }
  }
}

Box auto_domain(const CaseDef& def, const std::vector<Outline>& outlines) {
  Box box = body_box(def.bodies.front());
  auto grow = [&](Vec2 p) {
    box.lo = {std::min(box.lo.x, p.x), std::min(box.lo.y, p.y)};
    box.hi = {std::max(box.hi.x, p.x), std::max(box.hi.y, p.y)};
  };
  for (const BodyDef& b : def.bodies) grow(body_box(b).lo), grow(body_box(b).hi);
  for (const Outline& o : outlines)
    for (const Vec2 p : o.points()) grow(p);
  const double margin = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  return {box.lo - Vec2{margin, margin}, box.hi + Vec2{margin, margin}};
}

}  // namespace

structure::Outline target_outline(const TargetDef& t) {
  const RegisteredTarget* type = find_target_type(t.type);
  if (type == nullptr) throw std::invalid_argument("target_outline: unknown target type " + t.type);
  if (type->outline) return type->outline(t.def);
  const structure::WallGeometry w = type->build(t.def)->wall();
  return Outline(w.x, w.y, w.closed);
}

CaseDef resolve_case(CaseDef def) {
  const SourceLocation file{def.source, 0};
  const AutoValues was{def.domain_auto, !def.time.end.has_value()};
  const std::vector<Outline> outlines = outlines_of(def);
  check_bodies(def, outlines);
  if (def.domain_auto) {
    def.fluid.domain = auto_domain(def, outlines);
    def.domain_auto = false;
  }
  for (const BodyDef& b : def.bodies) {
    const Box box = body_box(b);
    if (!def.fluid.domain.contains(box.lo) || !def.fluid.domain.contains(box.hi))
      throw InputError(b.where, key_of(b), "lies (at least partly) outside the domain box",
                       "Enlarge [domain] box, or set box = \"auto\"");
  }
  for (const ProbeDef& p : def.probes) {
    if (p.type == "line") continue;
    const auto t = std::find_if(def.targets.begin(), def.targets.end(),
                                [&](const TargetDef& x) { return x.name == p.target; });
    if (t == def.targets.end())
      throw InputError(p.where, "probe." + p.name + ".target",
                       fmt::format("names no target: '{}'", p.target),
                       "Set target to the name of a [[target]]");
    const double d = outlines[static_cast<std::size_t>(t - def.targets.begin())].distance(p.at);
    if (d > 2.0 * def.fluid.spacing)
      throw InputError(p.where, "probe." + p.name + ".at",
                       fmt::format("is {:.4g} m from target '{}', farther than 2 spacings ({} m)",
                                   d, t->name, 2.0 * def.fluid.spacing),
                       "Put the probe on the target's wall");
  }
  double u0 = 0.0;
  for (const BodyDef& b : def.bodies) u0 = std::max(u0, norm(b.velocity));
  if (def.scaling_velocity_auto) {
    if (u0 == 0.0)
      throw InputError(file, "fluid.scaling_velocity",
                       "is \"auto\" (the impact speed), but no body moves",
                       "Set [fluid] scaling_velocity in m/s, e.g. scaling_velocity = 1.0");
    def.fluid.scaling_velocity = u0;
    def.scaling_velocity_auto = false;
  }
  if (!def.time.dt) {
    if (u0 == 0.0)
      throw InputError(file, "time.dt", "is \"auto\" (h / (3 u0)), but no body moves",
                       "Set [time] dt in s, e.g. dt = 1.0e-4");
    def.time.dt = def.fluid.spacing / (3.0 * u0);
    // The weakly compressible fluid: the shock, at c0 + 2 u0 (Tait's water: U = c0 + k u0,
    // k = 2), crosses half a spacing per step, so that it is resolved.
    if (def.fluid.model == fluid::FluidModel::weakly_compressible)
      def.time.dt =
          std::min(*def.time.dt, 0.5 * def.fluid.spacing / (def.fluid.sound_speed + 2.0 * u0));
  }
  if (!def.time.end) {
    if (u0 == 0.0)
      throw InputError(file, "time.end",
                       "is \"auto\" (first contact + 1.2 H/u0), but no body moves",
                       "Set [time] end in s, e.g. end = 0.01");
    double end = 0.0;
    for (const BodyDef& b : def.bodies) {
      const double speed = norm(b.velocity);
      if (speed == 0.0) continue;
      const Vec2 d = (1.0 / speed) * b.velocity;
      const double extent = body_extent(b, d);
      end = std::max(end, (gap_to_targets(b, outlines) + 1.2 * extent) / speed);
    }
    def.time.end = end;
  }
  if (!def.output.checkpoint_interval)
    def.output.checkpoint_interval = kCheckpointSteps * *def.time.dt;
  check_case_consistency(def, outlines, was);
  return def;
}

}  // namespace gannet::cases
