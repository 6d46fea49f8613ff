#include "structure/outline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gannet::structure {
namespace {

/// Whether the closed segments [a, b] and [c, d] share a point.
bool segments_touch(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto side = [](Vec2 p, Vec2 q, Vec2 r) {
    const double v = cross(q - p, r - p);
    return (v > 0.0) - (v < 0.0);
  };
  auto on = [](Vec2 p, Vec2 q, Vec2 r) {  // r on [p, q], given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  const int s1 = side(a, b, c), s2 = side(a, b, d), s3 = side(c, d, a), s4 = side(c, d, b);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  return (s1 == 0 && on(a, b, c)) || (s2 == 0 && on(a, b, d)) || (s3 == 0 && on(c, d, a)) ||
         (s4 == 0 && on(c, d, b));
}

/// The pairs (i, j) of segments of `first` and `second` (the same outline when equal) whose
/// bounding boxes overlap in x, each pair once, by a sweep over their x ranges: about linear for
/// an outline whose segments are short against its size. `visit(i, j)` returns true to stop.
template <class Visit>
void sweep_pairs(const Outline& first, const Outline& second, Visit visit) {
  struct Item {
    double lo, hi;
    std::size_t segment;
    bool second;
  };
  std::vector<Item> items;
  const bool same = &first == &second;
  for (int k = 0; k < (same ? 1 : 2); ++k) {
    const Outline& o = k == 0 ? first : second;
    for (std::size_t i = 0; i < o.segments(); ++i)
      items.push_back({std::min(o.a(i).x, o.b(i).x), std::max(o.a(i).x, o.b(i).x), i, k == 1});
  }
  std::sort(items.begin(), items.end(), [](const Item& u, const Item& v) {
    return u.lo != v.lo ? u.lo < v.lo : (u.second != v.second ? !u.second : u.segment < v.segment);
  });
  std::vector<Item> active;
  for (const Item& item : items) {
    std::erase_if(active, [&](const Item& a) { return a.hi < item.lo; });
    for (const Item& a : active) {
      if (!same && a.second == item.second) continue;
      const Item& f = same || !a.second ? a : item;  // the segment of `first`
      const Item& g = &f == &a ? item : a;
      if (visit(f.segment, g.segment)) return;
    }
    active.push_back(item);
  }
}

}  // namespace

Outline::Outline(std::vector<Vec2> points, bool closed)
    : points_(std::move(points)), closed_(closed) {
  if (points_.size() < (closed_ ? 3u : 2u))
    throw std::invalid_argument("Outline: needs at least 2 points, 3 when closed");
}

Outline::Outline(const std::vector<double>& x, const std::vector<double>& y, bool closed) {
  if (x.size() != y.size()) throw std::invalid_argument("Outline: needs as many x as y");
  points_.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) points_.push_back({x[i], y[i]});
  *this = Outline(std::move(points_), closed);
}

Vec2 Outline::normal(std::size_t i) const {
  const Vec2 t = b(i) - a(i);
  const double len = norm(t);
  return {-t.y / len, t.x / len};
}

Box Outline::bounds() const {
  Box box{points_[0], points_[0]};
  for (const Vec2& p : points_) {
    box.lo = {std::min(box.lo.x, p.x), std::min(box.lo.y, p.y)};
    box.hi = {std::max(box.hi.x, p.x), std::max(box.hi.y, p.y)};
  }
  return box;
}

double Outline::signed_area() const {
  double area = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) area += cross(a(i), b(i));
  return 0.5 * area;
}

std::optional<std::pair<std::size_t, std::size_t>> Outline::self_intersection() const {
  // Of the touching pairs of non-neighbours, the first in (i, j) order.
  const std::size_t n = segments();
  std::optional<std::pair<std::size_t, std::size_t>> first;
  sweep_pairs(*this, *this, [&](std::size_t u, std::size_t v) {
    const std::size_t i = std::min(u, v), j = std::max(u, v);
    if (j < i + 2 || (closed_ && i == 0 && j == n - 1)) return false;  // neighbours
    if (first && std::pair{i, j} >= *first) return false;
    if (segments_touch(a(i), b(i), a(j), b(j))) first = std::pair{i, j};
    return false;
  });
  return first;
}

bool Outline::meets(const Outline& other) const {
  bool touch = false;
  sweep_pairs(*this, other, [&](std::size_t i, std::size_t j) {
    touch = segments_touch(a(i), b(i), other.a(j), other.b(j));
    return touch;
  });
  return touch || other.contains(points_.front()) || contains(other.points().front());
}

bool Outline::contains(Vec2 p) const {
  if (!closed_) return false;
  bool in = false;
  const std::size_t n = points_.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 pi = points_[i], pj = points_[j];
    if ((pi.y > p.y) != (pj.y > p.y) && p.x < pj.x + (p.y - pj.y) * (pi.x - pj.x) / (pi.y - pj.y))
      in = !in;
  }
  return in;
}

Outline::Nearest Outline::nearest(Vec2 p) const {
  Nearest best{0, std::numeric_limits<double>::infinity(), points_[0]};
  for (std::size_t i = 0; i < segments(); ++i) {
    const Vec2 q = nearest_on_segment(p, a(i), b(i));
    const double d = norm(p - q);
    if (d < best.distance) best = {i, d, q};
  }
  return best;
}

Vec2 Outline::push_out(Vec2 p, double clearance) const {
  if (!(clearance >= 0.0))
    throw std::invalid_argument("Outline::push_out: clearance must be >= 0 m");
  const bool in = contains(p);
  const Nearest best = nearest(p);
  if (!in && best.distance >= clearance) return p;  // outside, far enough
  if (in && closed_) {
    // A tie between the two segments of a corner (p on the corner's bisector, as below a
    // symmetric apex): neither is the nearest, so go out along the bisector.
    const std::size_t n = points_.size();
    for (const std::size_t other : {(best.segment + n - 1) % n, (best.segment + 1) % n}) {
      const Vec2 q = nearest_on_segment(p, a(other), b(other));
      if (std::abs(norm(p - q) - best.distance) > 1e-12 * std::max(1.0, best.distance)) continue;
      const std::size_t corner = other == (best.segment + 1) % n ? other : best.segment;
      const Vec2 bisector = normal((corner + n - 1) % n) + normal(corner);
      const double len = norm(bisector);
      if (len > 0.0) return points_[corner] + (clearance / len) * bisector;
    }
  }
  return best.point + clearance * normal(best.segment);
}

std::size_t Outline::push_out_inside(std::vector<double>& x, std::vector<double>& y,
                                     double clearance) const {
  if (x.size() != y.size())
    throw std::invalid_argument("Outline::push_out_inside: needs as many x as y");
  const Box box = bounds();  // rejects almost every point before the O(points) inside test
  std::size_t moved = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec2 p{x[i], y[i]};
    if (!box.contains(p) || !contains(p)) continue;
    const Vec2 q = push_out(p, clearance);
    x[i] = q.x, y[i] = q.y;
    ++moved;
  }
  return moved;
}

}  // namespace gannet::structure
