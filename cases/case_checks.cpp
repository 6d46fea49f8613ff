#include "cases/case_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cases/target_registry.hpp"
#include "common/error.hpp"

namespace gannet::cases {

namespace {

using structure::Outline;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The distance between two outlines, m: 0 when they meet.
double outline_distance(const Outline& a, const Outline& b) {
  if (a.meets(b)) return 0.0;
  double d = kInf;
  for (const Vec2& p : a.points()) d = std::min(d, b.distance(p));
  for (const Vec2& p : b.points()) d = std::min(d, a.distance(p));
  return d;
}

std::string point(Vec2 p) {
  return fmt::format("({:.6g}, {:.6g}) m", p.x, p.y);
}

void check_scales(const CaseDef& def, const AutoValues& was) {
  const SourceLocation file{def.source, 0};
  const double h = def.fluid.spacing;
  const Box& box = def.fluid.domain;
  const double extent = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  if (!std::isfinite(extent) || extent / h > kMaxDomainSpacings)
    throw InputError(
        file, "domain.box",
        fmt::format("{}spans {:.4g} m, {:.3g} spacings h = {} m: more than {:g}, which a double "
                    "no longer resolves to the spacing",
                    was.domain ? "(\"auto\", the box around every body and target) " : "", extent,
                    extent / h, h, kMaxDomainSpacings),
        was.domain ? "Check the bodies' and targets' coordinates for a typo, or give [domain] box"
                   : "Give [domain] box a smaller extent, or a larger fluid.spacing");
  const double end = *def.time.end;
  if (end > kMaxEndTime)
    throw InputError(
        file, "time.end",
        fmt::format("is {:.4g} s of simulated time (dt = {:.4g} s), more than {:g} s{}", end,
                    *def.time.dt, kMaxEndTime,
                    was.end ? " (\"auto\": a gap and a length over the bodies' speed, "
                              "which is tiny)"
                            : ""),
        was.end ? "Give the moving bodies a speed in m/s, e.g. velocity = [0.0, -10.0], or set "
                  "[time] end in s"
                : "Set [time] end in s, e.g. end = 0.01");
}

void check_bodies(const CaseDef& def) {
  const double h = def.fluid.spacing;
  std::vector<Outline> outlines;
  for (const BodyDef& b : def.bodies) outlines.push_back(body_outline(b, h));
  for (std::size_t i = 0; i < def.bodies.size(); ++i)
    for (std::size_t j = i + 1; j < def.bodies.size(); ++j) {
      const double d = outline_distance(outlines[i], outlines[j]);
      if (d < 0.5 * h)
        throw InputError(
            def.bodies[j].where, "body." + def.bodies[j].name,
            fmt::format("overlaps body '{}' (line {}): their gap is {:.4g} m, under half a "
                        "spacing ({} m), so their particles would merge and fluid would be lost",
                        def.bodies[i].name, def.bodies[i].where.line, d, 0.5 * h),
            "Move one body clear of the other by at least one spacing, or make them one body");
    }
}

void check_targets(const CaseDef& def, const std::vector<Outline>& outlines) {
  for (std::size_t i = 0; i < def.targets.size(); ++i)
    for (std::size_t j = i + 1; j < def.targets.size(); ++j)
      if (outlines[i].meets(outlines[j]))
        throw InputError(
            def.targets[j].where, "target." + def.targets[j].name,
            fmt::format("crosses or lies on target '{}' (line {}): two walls may not share a "
                        "point, or the fluid is meshed across both",
                        def.targets[i].name, def.targets[i].where.line),
            "Move it clear of the other, or leave a gap of a fraction of a spacing (as the gate "
            "case does)");
}

void check_monitors(const CaseDef& def, const std::vector<Outline>& outlines) {
  const double reach = 2.0 * def.fluid.spacing;
  for (std::size_t k = 0; k < def.targets.size(); ++k) {
    const TargetDef& t = def.targets[k];
    const RegisteredTarget* type = find_target_type(t.type);
    if (type == nullptr || !type->monitors) continue;
    for (const structure::MonitorDef& m : type->monitors(t.def)) {
      const Outline& o = outlines[k];
      if (o.contains(m.at)) continue;
      const double d = o.distance(m.at);
      if (d > reach)
        throw InputError(
            t.where, fmt::format("target.{}.monitor.{}.at", t.name, m.name),
            fmt::format("{} is {:.4g} m from target '{}', farther than 2 spacings ({} m)",
                        point(m.at), d, t.name, reach),
            "Put the monitor on the target or inside it");
    }
  }
}

}  // namespace

Outline body_outline(const BodyDef& b, double h) {
  if (b.shape == "rectangle") {
    const Vec2 l = b.center - 0.5 * b.size, u = b.center + 0.5 * b.size;
    return Outline({{l.x, l.y}, {l.x, u.y}, {u.x, u.y}, {u.x, l.y}}, true);
  }
  const Vec2 d = (1.0 / norm(b.direction)) * b.direction, n{-d.y, d.x};
  auto at = [&](double s, double t) { return b.tip - s * d + t * n; };
  const double R = b.radius, L = b.length;
  std::vector<Vec2> points{at(L, R), at(L, -R)};
  if (b.shape == "bird_flat") {
    points.push_back(at(0.0, -R));
    points.push_back(at(0.0, R));
    return Outline(std::move(points), true);
  }
  // bird_hemi: the nose's half circle, centre R behind the tip, from -R to +R across.
  const int k = std::clamp(static_cast<int>(std::ceil(2.0 * std::numbers::pi * R / h)), 16, 4096);
  for (int i = 0; i <= k; ++i) {
    const double a = -0.5 * std::numbers::pi + std::numbers::pi * i / k;
    points.push_back(at(R - R * std::cos(a), R * std::sin(a)));
  }
  return Outline(std::move(points), true);
}

void check_case_consistency(const CaseDef& def, const std::vector<Outline>& outlines,
                            const AutoValues& was) {
  check_scales(def, was);
  check_bodies(def);
  check_targets(def, outlines);
  check_monitors(def, outlines);
}

std::vector<std::string> case_warnings(const CaseDef& def) {
  std::vector<std::string> warnings;
  const double end = def.time.end.value_or(0.0);
  for (const ProbeDef& p : def.probes) {
    std::vector<double> late;
    for (const double t : p.times)
      if (t > end) late.push_back(t);
    if (!late.empty())
      warnings.push_back(fmt::format(
          "line probe '{}' asks for {} time(s) after the end time {} s ({}{}): their profiles "
          "will not be written",
          p.name, late.size(), end, late.front(), late.size() > 1 ? ", ..." : ""));
  }
  return warnings;
}

}  // namespace gannet::cases
