#include "spring_plate.hpp"

#include <cmath>

#include "cases/target_registry.hpp"
#include "common/serial.hpp"

namespace spring {

using gannet::Vec2;
using gannet::structure::DefProblem;

std::optional<DefProblem> check(const SpringPlateDef& d) {
  if (d.start.y != d.end.y || !(d.end.x > d.start.x))
    return DefProblem{"end", "must be level with start and to its right",
                      "Give start and end the same y, end.x > start.x"};
  for (auto [field, value] : {std::pair{"thickness", d.thickness},
                              {"mass", d.mass},
                              {"stiffness", d.stiffness},
                              {"node_spacing", d.node_spacing}})
    if (!(value > 0.0) || !std::isfinite(value))
      return DefProblem{field, "must be > 0", "Give it a positive value"};
  return std::nullopt;
}

SpringPlate::SpringPlate(const SpringPlateDef& def) : def_(def) {
  if (const auto p = check(def)) gannet::structure::throw_invalid("spring_plate", *p);
  const Vec2 c[4] = {def.start, def.end, def.end + Vec2{0.0, -def.thickness},
                     def.start + Vec2{0.0, -def.thickness}};  // clockwise
  for (int s = 0; s < 4; ++s) {
    const Vec2 a = c[s], b = c[(s + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::lround(norm(b - a) / def.node_spacing)));
    for (int i = 0; i < n; ++i) rest_.push_back(a + (static_cast<double>(i) / n) * (b - a));
  }
}

gannet::structure::WallGeometry SpringPlate::wall() const {
  gannet::structure::WallGeometry g;
  for (const Vec2& p : rest_) {
    g.x.push_back(p.x), g.y.push_back(p.y + u_);
    g.vx.push_back(0.0), g.vy.push_back(v_);
  }
  g.closed = true;
  return g;
}

void SpringPlate::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  fx_ = fy_ = 0.0;
  for (std::size_t i = 0; i < fx.size(); ++i) fx_ += fx[i], fy_ += fy[i];
}

std::size_t SpringPlate::recover_penetration(const std::vector<double>&, const std::vector<double>&,
                                             std::vector<double>& x, std::vector<double>& y,
                                             double clearance) const {
  const auto g = wall();
  return gannet::structure::Outline(g.x, g.y, true).push_out_inside(x, y, clearance);
}

void SpringPlate::advance(double dt) {
  const double m = def_.mass, k = def_.stiffness;
  const double v = ((m / dt - k * dt / 4) * v_ - k * u_ + fy_) / (m / dt + k * dt / 4);
  u_ += dt * (v_ + v) / 2, v_ = v;
}

void SpringPlate::write_state(gannet::serial::Writer& out) const {
  out("u", u_), out("v", v_), out("fx", fx_), out("fy", fy_);
}

void SpringPlate::read_state(gannet::serial::Reader& in) {
  in("u", u_), in("v", v_), in("fx", fx_), in("fy", fy_);
}

std::vector<gannet::structure::Reported> SpringPlate::report() const {
  return {{"fx", fx_}, {"fy", fy_}, {"uy", u_}, {"vy", v_}};
}

void register_spring_plate() {
  using namespace gannet::cases;
  auto t = target_type<SpringPlate, SpringPlateDef>(
      "spring_plate", {"start", "end", "thickness", "mass", "stiffness", "node_spacing"},
      /*moves=*/true);
  t.read = [](const Scope& s, const TargetContext& context) {
    SpringPlateDef d;
    d.name = s.name();
    d.start = s.vec2("start", std::nullopt, "m", "[-0.4, 0.0]");
    d.end = s.vec2("end", std::nullopt, "m", "[0.4, 0.0]");
    d.thickness = s.number("thickness", d.thickness, kPositive, "m", "0.02");
    d.mass = s.number("mass", d.mass, kPositive, "kg/m", "124.8");
    d.stiffness = s.number("stiffness", d.stiffness, kPositive, "N/m^2", "1.2317e9");
    d.node_spacing = read_node_spacing(s, context);
    return d;
  };
  t.write = [](const SpringPlateDef& d, TomlWriter& w) {
    w.line("start", toml_vec(d.start), "m");
    w.line("end", toml_vec(d.end), "m");
    w.line("thickness", toml_number(d.thickness), "m");
    w.line("mass", toml_number(d.mass), "kg/m");
    w.line("stiffness", toml_number(d.stiffness), "N/m^2");
    w.line("node_spacing", toml_number(d.node_spacing), "m");
  };
  register_target(std::move(t));
}

}  // namespace spring
