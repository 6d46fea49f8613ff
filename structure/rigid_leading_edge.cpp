#include "structure/rigid_leading_edge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "structure/box2d_units.hpp"

namespace gannet::structure {
namespace {

Vec2 nearest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double s = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return a + s * ab;
}

// The nose's apex parameter: where derivative().y changes sign (the highest such point).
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
        if (fm == 0.0) lo = hi = mid;
        else (fm > 0.0 ? lo : hi) = mid;
      }
      consider(0.5 * (lo + hi));
    }
    u_prev = u, f_prev = f;
  }
  if (!(best_u > 0.0 && best_u < 1.0))
    throw std::invalid_argument(
        "RigidLeadingEdge: the nose has no apex (no point where its tangent is horizontal and y is highest); "
        "check nose_control_points");
  return best_u;
}

// Signed area of a closed polygon, m^2 (negative when clockwise).
double signed_area(const WallGeometry& w) {
  double a = 0.0;
  const std::size_t n = w.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    a += w.x[i] * w.y[j] - w.x[j] * w.y[i];
  }
  return 0.5 * a;
}

}  // namespace

struct RigidLeadingEdge::Box2D {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* body = nullptr;
  b2ChainShape chain;
  b2DynamicTree tree;                 // one proxy per wall segment
  std::vector<std::size_t> segments;  // proxy user data: the segment index
};

RigidLeadingEdge::RigidLeadingEdge(const RigidLeadingEdgeDef& def)
    : FixedTarget(def.name), def_(def), nose_(def.nose_control_points, def.degree),
      box2d_(std::make_unique<Box2D>()) {
  const double spacing = def.node_spacing;
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("RigidLeadingEdge '" + def.name + "': node_spacing must be a finite number > 0 m, not " +
                                std::to_string(spacing));
  if (!(spacing * kBox2DUnitsPerMetre > 2.0 * static_cast<double>(b2_linearSlop)))
    throw std::invalid_argument(
        "RigidLeadingEdge '" + def.name + "': node_spacing " + std::to_string(spacing) +
        " m is too small for the Box2D scale: it must exceed 2 b2_linearSlop = " +
        std::to_string(2.0 * static_cast<double>(b2_linearSlop) / kBox2DUnitsPerMetre) + " m");

  // Nodes: each half of the nose by arc length (so the apex is a node), then the straight
  // segments, never repeating a corner.
  u_apex_ = find_apex(nose_);
  apex_ = nose_.point(u_apex_);
  auto add = [&](Vec2 p) { wall_.x.push_back(p.x), wall_.y.push_back(p.y); };
  for (double u : nose_.parameters_at_arc_length(spacing, 0.0, u_apex_)) add(nose_.point(u));
  const std::vector<double> second = nose_.parameters_at_arc_length(spacing, u_apex_, 1.0);
  for (std::size_t i = 1; i < second.size(); ++i) add(nose_.point(second[i]));
  std::vector<Vec2> corners{def.nose_control_points.back()};
  corners.insert(corners.end(), def.straight_points.begin(), def.straight_points.end());
  corners.push_back(def.nose_control_points.front());
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const Vec2 a = corners[c], b = corners[c + 1];
    const double len = norm(b - a);
    if (!(len > 0.0)) continue;
    const long n = std::max(1L, std::lround(len / spacing));
    const bool last = c + 2 == corners.size();  // its end is node 0
    for (long k = 1; k <= (last ? n - 1 : n); ++k) add(a + (static_cast<double>(k) / static_cast<double>(n)) * (b - a));
  }
  const std::size_t count = wall_.x.size();
  if (count < 3) throw std::invalid_argument("RigidLeadingEdge '" + def.name + "': the outline needs >= 3 nodes");
  // Clockwise, so that the fluid outside is on the left of each a -> b. Node 0 stays first.
  const double area = signed_area(wall_);
  if (!(area != 0.0)) throw std::invalid_argument("RigidLeadingEdge '" + def.name + "': the outline encloses no area");
  if (area > 0.0) {
    std::reverse(wall_.x.begin() + 1, wall_.x.end());
    std::reverse(wall_.y.begin() + 1, wall_.y.end());
  }
  wall_.closed = true;
  wall_.vx.assign(count, 0.0);
  wall_.vy.assign(count, 0.0);

  // Box2D: one-sided chain edges collide on their right, so the loop is given counter-clockwise
  // (the reverse of the wall order) to face the fluid outside. Its vertices must be more than
  // b2_linearSlop apart (b2ChainShape asserts it).
  std::vector<b2Vec2> vertices;
  for (std::size_t i = count; i-- > 0;) vertices.push_back(to_box2d({wall_.x[i], wall_.y[i]}));
  for (std::size_t i = 0; i < count; ++i) {
    const b2Vec2 d = vertices[(i + 1) % count] - vertices[i];
    if (!(d.Length() > b2_linearSlop))
      throw std::invalid_argument("RigidLeadingEdge '" + def.name +
                                  "': two wall nodes are closer than Box2D's linear slop; a straight segment is "
                                  "shorter than the spacing allows, or node_spacing is too small for the Box2D scale");
  }
  b2BodyDef body_def;
  body_def.type = b2_staticBody;
  box2d_->body = box2d_->world.CreateBody(&body_def);
  box2d_->chain.CreateLoop(vertices.data(), static_cast<int32>(count));
  box2d_->body->CreateFixture(&box2d_->chain, 0.0f);
  // STACK.md: QueryAABB on a chain does not say which segment it hit, so a tree of segments.
  box2d_->segments.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    box2d_->segments[i] = i;
    const b2Vec2 a = to_box2d({wall_.x[i], wall_.y[i]});
    const b2Vec2 b = to_box2d({wall_.x[(i + 1) % count], wall_.y[(i + 1) % count]});
    b2AABB box;
    box.lowerBound = b2Min(a, b);
    box.upperBound = b2Max(a, b);
    box2d_->tree.CreateProxy(box, &box2d_->segments[i]);
  }
}

RigidLeadingEdge::~RigidLeadingEdge() = default;

void RigidLeadingEdge::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  FixedTarget::set_loads(fx, fy);
  moment_ = 0.0;
  for (std::size_t i = 0; i < fx.size(); ++i)
    moment_ += cross(Vec2{wall_.x[i], wall_.y[i]} - apex_, Vec2{fx[i], fy[i]});
}

Vec2 RigidLeadingEdge::outward_normal(std::size_t i) const {
  const std::size_t j = (i + 1) % wall_.x.size();
  const Vec2 t{wall_.x[j] - wall_.x[i], wall_.y[j] - wall_.y[i]};
  const double len = norm(t);
  return {-t.y / len, t.x / len};  // the left of a -> b: the fluid side
}

RigidLeadingEdge::Nearest RigidLeadingEdge::nearest(Vec2 p) const {
  const std::size_t n = wall_.x.size();
  auto node = [&](std::size_t i) { return Vec2{wall_.x[i % n], wall_.y[i % n]}; };
  Nearest best{n, std::numeric_limits<double>::infinity(), {}};
  auto consider = [&](std::size_t i) {
    const Vec2 q = nearest_on_segment(p, node(i), node(i + 1));
    const double d = norm(p - q);
    if (d < best.distance || (d == best.distance && i < best.segment)) best = {i, d, q};
  };
  struct Callback {
    const b2DynamicTree* tree;
    decltype(consider)* on_hit;
    bool QueryCallback(int32 proxy) {
      (*on_hit)(*static_cast<const std::size_t*>(tree->GetUserData(proxy)));
      return true;
    }
  } callback{&box2d_->tree, &consider};
  // Grow a box around p until it holds a segment nearer than its half-width: then no segment
  // outside it can be nearer. Segment 0's distance bounds the answer.
  const double bound = distance_to_segment(p, node(0), node(1));
  double r = std::min(2.0 * def_.node_spacing, bound);
  for (;;) {
    const double half = (r * (1.0 + 1e-6) + 1e-6) * kBox2DUnitsPerMetre;  // margin for float rounding
    b2AABB box;
    box.lowerBound = to_box2d(p) - b2Vec2(static_cast<float>(half), static_cast<float>(half));
    box.upperBound = to_box2d(p) + b2Vec2(static_cast<float>(half), static_cast<float>(half));
    box2d_->tree.Query(&callback, box);
    if (best.segment < n && best.distance <= r) return best;
    if (r >= bound) break;
    r = std::min(2.0 * r, bound);
  }
  for (std::size_t i = 0; i < n; ++i) consider(i);  // not reached unless float rounding defeats the margin
  return best;
}

double RigidLeadingEdge::distance(Vec2 p) const { return nearest(p).distance; }

bool RigidLeadingEdge::inside(Vec2 p) const {
  bool in = false;
  const std::size_t n = wall_.x.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = wall_.x[i], yi = wall_.y[i], xj = wall_.x[j], yj = wall_.y[j];
    if ((yi > p.y) != (yj > p.y) && p.x < xj + (p.y - yj) * (xi - xj) / (yi - yj)) in = !in;
  }
  return in;
}

Vec2 RigidLeadingEdge::push_out(Vec2 p, double clearance) const {
  if (!(clearance >= 0.0)) throw std::invalid_argument("RigidLeadingEdge::push_out: clearance must be >= 0 m");
  const bool in = inside(p);
  const Nearest best = nearest(p);
  if (!in && best.distance >= clearance) return p;  // already outside, far enough
  const std::size_t n = wall_.x.size();
  // A tie between the two segments at a vertex (p on the corner's bisector, as below a
  // symmetric apex): neither segment is "the nearest", so go out along the corner's bisector.
  for (std::size_t other : {(best.segment + n - 1) % n, (best.segment + 1) % n}) {
    const std::size_t j = (other + 1) % n;
    const Vec2 q = nearest_on_segment(p, {wall_.x[other], wall_.y[other]}, {wall_.x[j], wall_.y[j]});
    if (in && std::abs(norm(p - q) - best.distance) <= 1e-12 * std::max(1.0, best.distance)) {
      const std::size_t v = other == (best.segment + 1) % n ? other : best.segment;  // the shared vertex
      const Vec2 normal_sum = outward_normal((v + n - 1) % n) + outward_normal(v);
      const double len = norm(normal_sum);
      if (len > 0.0) return Vec2{wall_.x[v], wall_.y[v]} + (clearance / len) * normal_sum;
    }
  }
  return best.point + clearance * outward_normal(best.segment);
}

std::size_t RigidLeadingEdge::recover_penetration(const std::vector<double>& /*x0*/,
                                                  const std::vector<double>& /*y0*/,
                                                  std::vector<double>& x, std::vector<double>& y,
                                                  double clearance) const {
  // The outline's bounding box rejects almost every particle before the O(nodes) inside test.
  const auto [x_lo, x_hi] = std::minmax_element(wall_.x.begin(), wall_.x.end());
  const auto [y_lo, y_hi] = std::minmax_element(wall_.y.begin(), wall_.y.end());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec2 p{x[i], y[i]};
    if (p.x < *x_lo || p.x > *x_hi || p.y < *y_lo || p.y > *y_hi || !inside(p)) continue;
    const Vec2 q = push_out(p, clearance);
    x[i] = q.x, y[i] = q.y;
    ++moved;
  }
  return moved;
}

}  // namespace gannet::structure
