#include "structure/rigid_plate.hpp"

#include <box2d/b2_collision.h>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "structure/box2d_units.hpp"

namespace gannet::structure {

struct RigidPlate::Box2D {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* body = nullptr;
  b2EdgeShape edge;
};

std::optional<DefProblem> check(const RigidPlateDef& def) {
  for (const auto& [field, p] : {std::pair{"start", def.start}, std::pair{"end", def.end}})
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return DefProblem{field, fmt::format("must be finite, not [{}, {}] m", p.x, p.y),
                        "Give the plate's ends in m"};
  if (def.start.x == def.end.x && def.start.y == def.end.y)
    return DefProblem{"end", "is the same point as start", "Give the plate two distinct ends"};
  if (!(def.node_spacing > 0.0) || !std::isfinite(def.node_spacing))
    return DefProblem{"node_spacing",
                      fmt::format("must be a finite number > 0 m, not {}", def.node_spacing),
                      "Set node_spacing in m, e.g. node_spacing = 1.0e-3"};
  const double length = norm(def.end - def.start);
  if (!std::isfinite(length) || length / def.node_spacing > kMaxWallNodes)
    return DefProblem{"node_spacing",
                      fmt::format("{} m gives more than {:g} wall nodes on a plate of {} m",
                                  def.node_spacing, kMaxWallNodes, length),
                      "Increase node_spacing (it defaults to the fluid spacing h)"};
  return std::nullopt;
}

RigidPlate::RigidPlate(const RigidPlateDef& def)
    : FixedTarget(def.name), def_(def), box2d_(std::make_unique<Box2D>()) {
  if (const auto problem = check(def)) throw_invalid("RigidPlate '" + def.name + "'", *problem);
  outline_ = Outline({def.start, def.end}, false);
  const Vec2 along = def.end - def.start;
  const double length = norm(along);
  // Nodes at the centre and at spacing length/(2K) ~ node_spacing, so both ends are nodes too.
  const long half = std::max(1L, std::lround(0.5 * length / def.node_spacing));
  const long count = 2 * half + 1;
  for (long k = 0; k < count; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(count - 1);
    wall_.x.push_back(def.start.x + s * along.x);
    wall_.y.push_back(def.start.y + s * along.y);
  }
  wall_.x[half] = 0.5 * (def.start.x + def.end.x), wall_.y[half] = 0.5 * (def.start.y + def.end.y);
  wall_.vx.assign(wall_.x.size(), 0.0);
  wall_.vy.assign(wall_.x.size(), 0.0);

  b2BodyDef body_def;
  body_def.type = b2_staticBody;
  box2d_->body = box2d_->world.CreateBody(&body_def);
  box2d_->edge.SetTwoSided(to_box2d(def.start), to_box2d(def.end));
  box2d_->body->CreateFixture(&box2d_->edge, 0.0f);
}

RigidPlate::~RigidPlate() = default;

std::size_t RigidPlate::recover_penetration(const std::vector<double>& x0,
                                            const std::vector<double>& y0, std::vector<double>& x,
                                            std::vector<double>& y, double clearance) const {
  const Vec2 a = def_.start, b = def_.end;
  const Vec2 t = (1.0 / norm(b - a)) * (b - a);
  const Vec2 left{-t.y, t.x};  // the fluid side's normal
  const b2Transform& xf = box2d_->body->GetTransform();
  std::size_t moved = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec2 p0{x0[i], y0[i]}, p1{x[i], y[i]};
    const double s0 = dot(p0 - a, left), s1 = dot(p1 - a, left);
    if ((s0 >= 0.0) == (s1 >= 0.0)) continue;  // same side: cannot have crossed (cheap reject)
    b2RayCastInput in;
    in.p1 = to_box2d(p0), in.p2 = to_box2d(p1), in.maxFraction = 1.0f;
    b2RayCastOutput out;
    if (!box2d_->edge.RayCast(&out, in, xf, 0)) continue;  // passed beside the plate's ends
    // The crossing point in double (the ray's fraction is float), then `clearance` back.
    const double f = s0 / (s0 - s1);
    const Vec2 hit = p0 + f * (p1 - p0);
    const Vec2 back = hit + (s0 >= 0.0 ? clearance : -clearance) * left;
    x[i] = back.x, y[i] = back.y;
    ++moved;
  }
  return moved;
}

}  // namespace gannet::structure
