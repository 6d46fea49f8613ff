#include "structure/rigid_leading_edge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include <fmt/format.h>

#include "structure/box2d_units.hpp"

namespace gannet::structure {
namespace {

constexpr std::string_view kNoseExample = "[[-0.040, -0.100], [0.0, 0.100], [0.040, -0.100]]";

// The nose's apex parameter: where derivative().y changes sign (the highest such point), or -1
// when there is none inside (0, 1).
double find_apex(const BSpline& nose) {
  constexpr int kSamples = 256;
  double best_u = -1.0, best_y = -std::numeric_limits<double>::infinity();
  auto consider = [&](double u) {
    const double y = nose.point(u).y;
    if (y > best_y) best_y = y, best_u = u;
  };
  double u_prev = 0.0, f_prev = nose.derivative(0.0).y;
  for (int i = 1; i <= kSamples; ++i) {
    const double u = static_cast<double>(i) / kSamples;
    const double f = nose.derivative(u).y;
    if (f == 0.0 && u < 1.0) {
      consider(u);
    } else if (f_prev > 0.0 && f < 0.0) {  // a maximum of y: bisect to full precision
      double lo = u_prev, hi = u;
      for (int it = 0; it < 200 && hi - lo > 0.0; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        const double fm = nose.derivative(mid).y;
        if (fm == 0.0)
          lo = hi = mid;
        else
          (fm > 0.0 ? lo : hi) = mid;
      }
      consider(0.5 * (lo + hi));
    }
    u_prev = u, f_prev = f;
  }
  return best_u > 0.0 && best_u < 1.0 ? best_u : -1.0;
}

}  // namespace

/// The wall of a leading edge: its nose, its nodes clockwise (node 0 first), the apex parameter.
struct RigidLeadingEdge::Geometry {
  BSpline nose;
  std::vector<Vec2> nodes;  ///< m
  double u_apex = 0.5;
};

/// The wall nodes: each half of the nose by arc length (so the apex is a node), then the
/// straight segments, never repeating a corner; or what is wrong with the definition.
std::variant<RigidLeadingEdge::Geometry, DefProblem> RigidLeadingEdge::geometry_of(
    const RigidLeadingEdgeDef& def) {
  const double spacing = def.node_spacing;
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    return DefProblem{"node_spacing", fmt::format("must be a finite number > 0 m, not {}", spacing),
                      "Set node_spacing in m, e.g. node_spacing = 1.0e-3"};
  if (!(spacing * kBox2DUnitsPerMetre > 2.0 * static_cast<double>(b2_linearSlop)))
    return DefProblem{
        "node_spacing",
        fmt::format(
            "{} m is too small for the Box2D scale: it must exceed 2 b2_linearSlop = {:.3g} m",
            spacing, 2.0 * static_cast<double>(b2_linearSlop) / kBox2DUnitsPerMetre),
        "Increase node_spacing (it defaults to the fluid spacing h)"};
  if (def.degree < 1)
    return DefProblem{"degree", fmt::format("must be an integer >= 1, not {}", def.degree),
                      "Set e.g. degree = 2"};
  const std::size_t count = def.nose_control_points.size();
  if (count < static_cast<std::size_t>(def.degree) + 1)
    return DefProblem{
        "nose",
        fmt::format(
            "has {} control point{}, too few for a B-spline of degree {}: it needs at least "
            "degree + 1 = {}",
            count, count == 1 ? "" : "s", def.degree, def.degree + 1),
        fmt::format(
            "Give at least {} control points, e.g. nose = {} with degree = 2, or lower degree",
            def.degree + 1, kNoseExample)};
  for (const std::vector<Vec2>* points : {&def.nose_control_points, &def.straight_points})
    for (const Vec2 p : *points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        return DefProblem{points == &def.straight_points ? "straight" : "nose",
                          "must have finite points", "Give every point as [x, y] in m"};
  // The nodes' count before any is made: the control polygon is at least as long as the curve.
  double length = 0.0;
  std::vector<Vec2> loop = def.nose_control_points;
  loop.insert(loop.end(), def.straight_points.begin(), def.straight_points.end());
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += norm(loop[(i + 1) % loop.size()] - loop[i]);
  if (!std::isfinite(length) || length / spacing > kMaxWallNodes)
    return DefProblem{
        "node_spacing",
        fmt::format("{} m gives more than {:g} wall nodes on an outline of about {} m", spacing,
                    kMaxWallNodes, length),
        "Increase node_spacing (it defaults to the fluid spacing h)"};
  Geometry g{BSpline(def.nose_control_points, def.degree), {}, 0.5};
  const BSpline& nose = g.nose;
  g.u_apex = find_apex(nose);
  if (g.u_apex < 0.0)
    return DefProblem{
        "nose",
        "has no apex: its curve has no point where the tangent is horizontal and y is highest",
        fmt::format("Give nose control points whose curve has a highest point with a horizontal "
                    "tangent inside it, e.g. nose = {}",
                    kNoseExample)};
  std::vector<Vec2>& nodes = g.nodes;
  for (double u : nose.parameters_at_arc_length(spacing, 0.0, g.u_apex))
    nodes.push_back(nose.point(u));
  const std::vector<double> second = nose.parameters_at_arc_length(spacing, g.u_apex, 1.0);
  for (std::size_t i = 1; i < second.size(); ++i) nodes.push_back(nose.point(second[i]));
  std::vector<Vec2> corners{def.nose_control_points.back()};
  corners.insert(corners.end(), def.straight_points.begin(), def.straight_points.end());
  corners.push_back(def.nose_control_points.front());
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const Vec2 a = corners[c], b = corners[c + 1];
    const double len = norm(b - a);
    if (!(len > 0.0)) continue;
    const long n = std::max(1L, std::lround(len / spacing));
    const bool last = c + 2 == corners.size();  // its end is node 0
    for (long k = 1; k <= (last ? n - 1 : n); ++k)
      nodes.push_back(a + (static_cast<double>(k) / static_cast<double>(n)) * (b - a));
  }
  const std::string outline_fix =
      "Check nose, straight and node_spacing: the outline must be a closed polygon enclosing an "
      "area, its "
      "segments longer than node_spacing allows";
  if (nodes.size() < 3) return DefProblem{"", "has an outline of fewer than 3 nodes", outline_fix};
  // Clockwise, so that the fluid outside is on the left of each a -> b. Node 0 stays first.
  const double area = Outline(nodes, true).signed_area();
  if (!(area != 0.0)) return DefProblem{"", "has an outline that encloses no area", outline_fix};
  if (area > 0.0) std::reverse(nodes.begin() + 1, nodes.end());
  if (const auto cross = Outline(nodes, true).self_intersection())
    return DefProblem{
        def.straight_points.empty() ? "nose" : "straight",
        fmt::format("makes an outline that crosses itself (near ({:.4g}, {:.4g}) m and ({:.4g}, "
                    "{:.4g}) m): the corners of straight must run from the nose's last control "
                    "point back to its first without crossing the nose",
                    nodes[cross->first].x, nodes[cross->first].y, nodes[cross->second].x,
                    nodes[cross->second].y),
        fmt::format("Give straight points below the nose, e.g. straight = [[0.0, -0.300]] for "
                    "nose = {}",
                    kNoseExample)};
  // Box2D's chain (b2ChainShape asserts it) needs its vertices more than b2_linearSlop apart.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const b2Vec2 d = to_box2d(nodes[(i + 1) % nodes.size()]) - to_box2d(nodes[i]);
    if (!(d.Length() > b2_linearSlop))
      return DefProblem{
          "",
          "has two wall nodes closer than Box2D's linear slop: a straight segment is shorter "
          "than the spacing allows, or node_spacing is too small for the Box2D scale",
          outline_fix};
  }
  return g;
}

std::optional<DefProblem> check(const RigidLeadingEdgeDef& def) {
  auto g = RigidLeadingEdge::geometry_of(def);
  if (auto* problem = std::get_if<DefProblem>(&g)) return std::move(*problem);
  return std::nullopt;
}

struct RigidLeadingEdge::Box2D {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* body = nullptr;
  b2ChainShape chain;
};

RigidLeadingEdge::Geometry RigidLeadingEdge::checked_geometry(const RigidLeadingEdgeDef& def) {
  auto geometry = geometry_of(def);
  if (const auto* problem = std::get_if<DefProblem>(&geometry))
    throw_invalid("RigidLeadingEdge '" + def.name + "'", *problem);
  return std::get<Geometry>(std::move(geometry));
}

RigidLeadingEdge::RigidLeadingEdge(const RigidLeadingEdgeDef& def)
    : RigidLeadingEdge(def, checked_geometry(def)) {}

RigidLeadingEdge::RigidLeadingEdge(const RigidLeadingEdgeDef& def, const Geometry& g)
    : FixedTarget(def.name),
      def_(def),
      nose_(g.nose),
      u_apex_(g.u_apex),
      apex_(g.nose.point(g.u_apex)),
      outline_(g.nodes, true),
      box2d_(std::make_unique<Box2D>()) {
  const std::size_t count = g.nodes.size();
  for (const Vec2 p : g.nodes) wall_.x.push_back(p.x), wall_.y.push_back(p.y);
  wall_.closed = true;
  wall_.vx.assign(count, 0.0);
  wall_.vy.assign(count, 0.0);

  // Box2D: one-sided chain edges collide on their right, so the loop is given counter-clockwise
  // (the reverse of the wall order) to face the fluid outside.
  std::vector<b2Vec2> vertices;
  for (std::size_t i = count; i-- > 0;) vertices.push_back(to_box2d(g.nodes[i]));
  b2BodyDef body_def;
  body_def.type = b2_staticBody;
  box2d_->body = box2d_->world.CreateBody(&body_def);
  box2d_->chain.CreateLoop(vertices.data(), static_cast<int32>(count));
  box2d_->body->CreateFixture(&box2d_->chain, 0.0f);
}

RigidLeadingEdge::~RigidLeadingEdge() = default;

void RigidLeadingEdge::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  FixedTarget::set_loads(fx, fy);
  moment_ = 0.0;
  for (std::size_t i = 0; i < fx.size(); ++i)
    moment_ += cross(Vec2{wall_.x[i], wall_.y[i]} - apex_, Vec2{fx[i], fy[i]});
}

std::size_t RigidLeadingEdge::recover_penetration(const std::vector<double>& /*x0*/,
                                                  const std::vector<double>& /*y0*/,
                                                  std::vector<double>& x, std::vector<double>& y,
                                                  double clearance) const {
  return outline_.push_out_inside(x, y, clearance);
}

}  // namespace gannet::structure
