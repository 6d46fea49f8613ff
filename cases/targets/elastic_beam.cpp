// The case format's "elastic_beam": an elastic beam of finite thickness, co-rotational
// Euler-Bernoulli elements integrated by SUNDIALS IDA (structure/elastic_beam.hpp).

#include <fmt/format.h>

#include "cases/target_registry.hpp"
#include "structure/elastic_beam.hpp"

namespace gannet::cases {
namespace {

using structure::BeamEnd;
using structure::ElasticBeamDef;

BeamEnd end_condition(const Scope& s, std::string_view key, BeamEnd fallback) {
  return *structure::beam_end_from_string(
      s.choice(key, std::string(structure::to_string(fallback)), {"clamped", "pinned", "free"}));
}

ElasticBeamDef read_elastic_beam(const Scope& s, const TargetContext& context) {
  ElasticBeamDef t;
  t.name = s.name();
  t.node_spacing = read_node_spacing(s, context);
  t.gravity = read_gravity(s, context);
  t.monitors = read_monitors(s);
  t.start = s.vec2("start", std::nullopt, "m", "[-0.4, 0.0]");
  t.end = s.vec2("end", std::nullopt, "m", "[0.4, 0.0]");
  t.thickness = s.number("thickness", std::nullopt, kPositive, "m", "0.00635");
  t.density = s.number("density", std::nullopt, kPositive, "kg/m^3", "2700.0");
  t.youngs_modulus = s.number("youngs_modulus", std::nullopt, kPositive, "Pa", "69.0e9");
  t.poisson_ratio =
      s.number("poisson_ratio", t.poisson_ratio, Range{-1.0, 0.5, true, true}, "", "0.3");
  t.plane_strain = s.boolean("plane_strain", t.plane_strain);
  t.elements = s.integer("elements", t.elements, 1, "20");
  t.start_condition = end_condition(s, "start_condition", t.start_condition);
  t.end_condition = end_condition(s, "end_condition", t.end_condition);
  // The beam alone may float free (its tests do); in a case, something must hold it.
  if (t.start_condition == BeamEnd::free && t.end_condition == BeamEnd::free)
    s.fail_at(s.has("end_condition") ? "end_condition" : "start_condition",
              "leaves the beam free at both ends: nothing holds it",
              "Hold one end, e.g. start_condition = \"clamped\"");
  t.rayleigh_alpha = s.number("rayleigh_alpha", t.rayleigh_alpha, kNonNegative, "1/s", "0.0");
  t.rayleigh_beta = s.number("rayleigh_beta", t.rayleigh_beta, kNonNegative, "s", "0.0");
  return t;
}

void write_elastic_beam(const ElasticBeamDef& t, TomlWriter& w) {
  w.line("start", toml_vec(t.start), "m");
  w.line("end", toml_vec(t.end), "m");
  w.line("thickness", toml_number(t.thickness), "m");
  w.line("density", toml_number(t.density), "kg/m^3");
  w.line("youngs_modulus", toml_number(t.youngs_modulus), "Pa");
  w.line("poisson_ratio", toml_number(t.poisson_ratio));
  w.line("plane_strain", toml_bool(t.plane_strain));
  w.line("elements", std::to_string(t.elements));
  w.line("start_condition", toml_quoted(structure::to_string(t.start_condition)));
  w.line("end_condition", toml_quoted(structure::to_string(t.end_condition)));
  w.line("rayleigh_alpha", toml_number(t.rayleigh_alpha), "1/s");
  w.line("rayleigh_beta", toml_number(t.rayleigh_beta), "s");
  w.line("gravity", toml_vec(t.gravity), "m/s^2");
  w.line("node_spacing", toml_number(t.node_spacing), "m");
  write_monitors(t.monitors, w);
}

}  // namespace

void register_elastic_beam() {
  // The keys, in the order the messages list them.
  // clang-format off
  std::vector<std::string> keys{
      "start", "end", "thickness", "density", "youngs_modulus", "poisson_ratio", "plane_strain",
      "elements", "start_condition", "end_condition", "rayleigh_alpha", "rayleigh_beta", "gravity",
      "node_spacing", "monitor"};
  // clang-format on
  auto t =
      target_type<structure::ElasticBeam, ElasticBeamDef>("elastic_beam", std::move(keys), true);
  t.read = read_elastic_beam;
  t.write = write_elastic_beam;
  t.memory = [](const ElasticBeamDef& d) { return structure::ida_memory_estimate(d); };
  t.monitors = [](const ElasticBeamDef& d) { return d.monitors; };
  register_target(std::move(t));
}

}  // namespace gannet::cases
