// read_case_file, read_case_string and to_toml (case_reader.hpp): a case file's TOML, with its
// --set overrides, read into a CaseDef, every value checked once, and a CaseDef written back as
// TOML. Filling in the "auto" values (resolve_case) is in case_resolve.cpp.

#include "cases/case_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "cases/target_registry.hpp"
#include "cases/toml_reader.hpp"
#include "cases/toml_writer.hpp"
#include "common/version.hpp"

namespace gannet::cases {
namespace {

/// The fastest body, m/s: beyond any impact gannet models, and ρ u² stays far from overflow.
constexpr double kMaxSpeed = 1e5;
/// The most halvings of a failed step: 2^-30 dt is 1e-9 dt, and each costs a whole attempt.
constexpr int kMaxRetries = 30;

/// The case file's words for the values of an enum: one table, which the reader and to_toml()
/// share, so that a new value is one new line.
template <class E>
using Words = std::vector<std::pair<std::string_view, E>>;

const Words<fluid::WallCondition> kWallWords{{"no_slip", fluid::WallCondition::no_slip},
                                             {"no_slip_nodal", fluid::WallCondition::no_slip_nodal},
                                             {"free_slip", fluid::WallCondition::free_slip}};
const Words<fluid::FluidModel> kModelWords{
    {"incompressible", fluid::FluidModel::incompressible},
    {"weakly_compressible", fluid::FluidModel::weakly_compressible}};
const Words<fluid::PspgTau> kTauWords{{"paper", fluid::PspgTau::paper},
                                      {"tezduyar", fluid::PspgTau::tezduyar}};
const Words<fluid::PspgSurface> kSurfaceWords{{"conservative", fluid::PspgSurface::conservative},
                                              {"paper", fluid::PspgSurface::paper}};
const Words<fluid::LinearSolverKind> kSolverWords{{"umfpack", fluid::LinearSolverKind::umfpack},
                                                  {"fgmres", fluid::LinearSolverKind::fgmres}};

/// The value of `key`, one of `words`, or `fallback` when it is absent.
template <class E>
E read_word(const Scope& s, std::string_view key, const Words<E>& words, E fallback) {
  std::vector<std::string_view> allowed;
  std::string fallback_word;
  for (const auto& [word, value] : words) {
    allowed.push_back(word);
    if (value == fallback) fallback_word = word;
  }
  const std::string v = s.choice(key, fallback_word, allowed);
  for (const auto& [word, value] : words)
    if (word == v) return value;
  return fallback;  // unreachable: choice() accepts only the words
}

/// The word of `value` in `words`, quoted for TOML.
template <class E>
std::string quoted_word(const Words<E>& words, E value) {
  for (const auto& [word, v] : words)
    if (v == value) return fmt::format("\"{}\"", word);
  return "\"\"";  // unreachable: every value has its word
}

std::vector<std::string_view> target_type_names() {
  std::vector<std::string_view> types;
  for (const RegisteredTarget& t : target_types()) types.push_back(t.name);
  return types;
}

/// The tables of a case file and their keys; a [[target]] takes the keys of every registered
/// type (each type then refuses the keys that are not its own).
std::vector<TableSchema> schema() {
  std::vector<std::string> target_keys{"name", "type"};
  for (const RegisteredTarget& t : target_types())
    for (const std::string& key : t.keys)
      if (std::find(target_keys.begin(), target_keys.end(), key) == target_keys.end())
        target_keys.push_back(key);
  std::vector<TableSchema> tables{
      {"case", false, {"name", "description"}},
      {"fluid",
       false,
       {"density", "viscosity", "gravity", "spacing", "alpha", "omega", "gamma", "contact_distance",
        "initial_contact_distance", "mass_correction", "scaling_velocity", "wall_condition",
        "model", "sound_speed", "tait_exponent"}},
      {"solver",
       false,
       {"picard_tolerance", "picard_max_iterations", "linear_solver", "pspg_tau", "pspg_surface"}},
      {"time", false, {"dt", "end", "max_retries", "hold_steps"}},
      {"domain", false, {"box"}},
      {"coupling", false, {"scheme", "omega", "tolerance", "max_iterations", "reuse"}},
      {"output",
       false,
       {"vtk_interval", "checkpoint_interval", "progress", "render", "render_field",
        "render_every"}},
      {"body",
       true,
       {"name", "shape", "center", "size", "tip", "radius", "length", "direction", "velocity"}},
      {"target", true, std::move(target_keys)},
      {"probe", true, {"name", "type", "target", "at", "times"}},
  };
  for (TableSchema& t : tables)
    if (t.name == "target") t.first_key = "type", t.choices = target_type_names();
  return tables;
}

// ---------------------------------------------------------------------------------------------
// TOML -> CaseDef, checking every value once.

class Reader {
 public:
  Reader(std::string source, std::vector<TableSchema> schema)
      : source_(std::move(source)), schema_(std::move(schema)) {}

  CaseDef read(const CaseDocument& doc, const std::string& default_name) const {
    doc.check_tables(schema_);
    CaseDef def;
    def.source = source_;
    read_case(doc.table(table("case")), def, default_name);
    read_fluid(doc.table(table("fluid")), def);
    read_solver(doc.table(table("solver")), def.fluid);
    read_time(doc.table(table("time")), def.time);
    read_domain(doc.table(table("domain")), def);
    const Scope coupling = doc.table(table("coupling"));
    read_coupling(coupling, def.coupling);
    read_output(doc.table(table("output")), def.output);
    read_bodies(doc, def);
    read_targets(doc, def);
    check_scheme(coupling, def);
    read_probes(doc, def);
    return def;
  }

 private:
  const TableSchema& table(std::string_view name) const {
    return *std::find_if(schema_.begin(), schema_.end(),
                         [&](const TableSchema& t) { return t.name == name; });
  }

  // The tables.

  void read_case(const Scope& s, CaseDef& def, const std::string& default_name) const {
    def.name = s.text("name", default_name);
    const bool control = std::any_of(def.name.begin(), def.name.end(), [](char c) {
      return (static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f;
    });
    if (def.name.empty() || def.name.size() > 200 || control)
      s.fail_at("name",
                "must be 1 to 200 characters without a line break or another control character "
                "but tab (it titles the rendered frames and the run's messages)",
                "Give the case a name, e.g. name = \"jet_plate\"");
    def.description = s.text("description", "");
  }

  void read_fluid(const Scope& s, CaseDef& def) const {
    fluid::FluidDef& f = def.fluid;
    f.model = read_word(s, "model", kModelWords, fluid::FluidModel::incompressible);
    f.density = s.number("density", f.density, kPositive, "kg/m^3", "1000.0");
    f.sound_speed = s.number("sound_speed", f.sound_speed, kPositive, "m/s", "1483.0");
    f.tait_exponent =
        s.number("tait_exponent", f.tait_exponent, Range{1.0, 100.0, false, false}, "", "7.15");
    f.viscosity = s.number("viscosity", f.viscosity, kPositive, "Pa s", "1.0e-3");
    f.gravity = s.vec2("gravity", f.gravity, "m/s^2", "[0.0, -9.81]");
    f.spacing = s.number("spacing", std::nullopt, kPositive, "m", "1.0e-3");
    f.alpha = s.number("alpha", f.alpha, kPositive, "multiples of h", "1.2");
    f.omega = s.number("omega", f.omega, kPositive, "", "0.5");
    f.gamma = s.number("gamma", f.gamma, kUnitOpen, "multiples of h", "0.5");
    const Range below_alpha{0.0, f.alpha, true, true};
    f.contact_distance =
        s.number("contact_distance", f.contact_distance, kPositive, "multiples of h", "0.4");
    if (!below_alpha.contains(f.contact_distance))
      throw InputError(
          s.has("contact_distance") ? s.where("contact_distance")
          : s.has("alpha")          ? s.where("alpha")
                                    : SourceLocation{source_, 0},
          s.dotted("contact_distance"),
          fmt::format("must be {} (below alpha = {}), not {}", below_alpha.describe(), f.alpha,
                      f.contact_distance),
          "Set contact_distance below alpha, e.g. contact_distance = 0.4 with alpha = 1.2");
    f.initial_contact_distance = s.number("initial_contact_distance", f.contact_distance, kPositive,
                                          "multiples of h", "0.7");
    if (!below_alpha.contains(f.initial_contact_distance))
      throw InputError(s.has("initial_contact_distance") ? s.where("initial_contact_distance")
                                                         : SourceLocation{source_, 0},
                       s.dotted("initial_contact_distance"),
                       fmt::format("must be {} (below alpha = {}), not {}", below_alpha.describe(),
                                   f.alpha, f.initial_contact_distance),
                       "Set initial_contact_distance below alpha, e.g. 0.7 with alpha = 1.2");
    f.mass_correction = s.number("mass_correction", f.mass_correction, kUnitClosed, "", "0.2");
    const std::optional<double> u = s.number_or_auto("scaling_velocity", kPositive, "m/s", "10.0");
    def.scaling_velocity_auto = !u.has_value();
    f.scaling_velocity = u.value_or(0.0);
    f.wall_condition = read_word(s, "wall_condition", kWallWords, fluid::WallCondition::no_slip);
  }

  void read_solver(const Scope& s, fluid::FluidDef& f) const {
    f.picard_tolerance = s.number("picard_tolerance", f.picard_tolerance, kUnitOpen, "", "1.0e-6");
    f.picard_max_iterations = s.integer("picard_max_iterations", f.picard_max_iterations, 1, "10");
    // The weakly compressible fluid's steps are acoustic (dt ~ h / c0): the paper's tau, h/(2U),
    // is then tens of steps, and its pressure diffusion smears the shock and fails the step.
    f.pspg_tau =
        read_word(s, "pspg_tau", kTauWords,
                  f.model == fluid::FluidModel::weakly_compressible ? fluid::PspgTau::tezduyar
                                                                    : fluid::PspgTau::paper);
    f.pspg_surface = read_word(s, "pspg_surface", kSurfaceWords, fluid::PspgSurface::paper);
    f.linear_solver = read_word(s, "linear_solver", kSolverWords, fluid::LinearSolverKind::fgmres);
  }

  void read_time(const Scope& s, TimeDef& t) const {
    t.dt = s.number_or_auto("dt", kPositive, "s", "1.0e-5");
    t.end = s.number_or_auto("end", kPositive, "s", "0.02");
    t.max_retries = s.integer("max_retries", t.max_retries, 0, "4");
    if (t.max_retries > kMaxRetries)
      s.fail_at("max_retries",
                fmt::format("must be at most {} (dt / 2^{} is {:.1e} dt, and each retry is a whole "
                            "attempt of the step), not {}",
                            kMaxRetries, kMaxRetries, std::ldexp(1.0, -kMaxRetries), t.max_retries),
                "Set e.g. max_retries = 4");
    t.hold_steps = s.integer("hold_steps", t.hold_steps, 0, "4");
  }

  void read_domain(const Scope& s, CaseDef& def) const {
    def.domain_auto = !s.has("box") || s.is_auto("box");
    if (def.domain_auto) return;
    const std::optional<std::vector<Vec2>> corners = s.try_points("box");
    const std::string fix =
        "Write box = [[xmin, ymin], [xmax, ymax]] in m, e.g. "
        "box = [[-0.3, -0.2], [0.3, 0.3]], or box = \"auto\"";
    if (!corners || corners->size() != 2)
      s.fail_at("box",
                fmt::format("must be [[xmin, ymin], [xmax, ymax]] in m or \"auto\", not {}",
                            s.show("box")),
                fix);
    const Vec2 lo = (*corners)[0], hi = (*corners)[1];
    if (!(lo.x < hi.x && lo.y < hi.y))
      s.fail_at("box", fmt::format("must have xmin < xmax and ymin < ymax, not {}", s.show("box")),
                fix);
    def.fluid.domain = {lo, hi};
  }

  void read_coupling(const Scope& s, CouplingDef& c) const {
    c.scheme = s.choice("scheme", c.scheme, {"one_way", "explicit", "implicit", "iqn_ils"});
    c.omega = s.number("omega", c.omega, Range{0.0, 1.0, true, false}, "", "0.5");
    c.tolerance = s.number("tolerance", c.tolerance, kUnitOpen, "", "1.0e-6");
    c.max_iterations = s.integer("max_iterations", c.max_iterations, 1, "20");
    c.reuse = s.integer("reuse", c.reuse, 0, "5");
  }

  void read_output(const Scope& s, OutputDef& o) const {
    o.vtk_interval = s.number("vtk_interval", o.vtk_interval, kNonNegative, "s", "1.0e-3");
    o.checkpoint_interval = s.number_or_auto("checkpoint_interval", kNonNegative, "s", "1.0e-3");
    o.progress = s.boolean("progress", o.progress);
    o.render = s.boolean("render", o.render);
    o.render_field = s.choice("render_field", o.render_field, {"pressure", "velocity", "fragment"});
    o.render_every = s.integer("render_every", o.render_every, 1, "2");
  }

  /// The keys of each body shape, for messages.
  static std::string shape_keys(const std::string& shape) {
    return shape == "rectangle" ? "a rectangle body takes center and size"
                                : fmt::format(
                                      "a {} body takes tip, radius, length and optionally "
                                      "direction",
                                      shape);
  }

  void read_bodies(const CaseDocument& doc, CaseDef& def) const {
    for (const Scope& s : doc.elements(table("body"))) {
      BodyDef b;
      b.where = s.where();
      b.name = s.name();
      b.shape = s.choice("shape", std::nullopt, {"rectangle", "bird_hemi", "bird_flat"});
      const bool rectangle = b.shape == "rectangle";
      const std::string keys = shape_keys(b.shape);
      // Keys of the other shapes are errors, not silently ignored.
      for (std::string_view key :
           rectangle ? std::vector<std::string_view>{"tip", "radius", "length", "direction"}
                     : std::vector<std::string_view>{"center", "size"})
        if (s.has(key))
          s.fail_at(key, fmt::format("is not used by a {} body ({})", b.shape, keys),
                    fmt::format("Remove it: {}", keys));
      // A missing key: the message names the keys the shape needs.
      auto need = [&](std::string_view key, std::string_view example) {
        if (!s.has(key)) s.missing(key, example, keys);
      };
      if (rectangle) {
        need("center", "[0.0, 0.051]");
        need("size", "[0.020, 0.100]");
        b.center = s.vec2("center", std::nullopt, "m", "[0.0, 0.051]");
        b.size = s.vec2("size", std::nullopt, "m", "[0.020, 0.100]");
        if (!(b.size.x > 0.0 && b.size.y > 0.0))
          s.fail_at("size",
                    fmt::format("must be positive (width, height) in m, not {}", s.show("size")),
                    "Set size = [width, height], e.g. size = [0.020, 0.100]");
      } else {
        need("tip", "[0.0, 0.075]");
        need("radius", "0.06");
        need("length", b.shape == "bird_hemi" ? "0.18" : "0.16712");
        b.tip = s.vec2("tip", std::nullopt, "m", "[0.0, 0.075]");
        b.radius = s.number("radius", std::nullopt, kPositive, "m", "0.06");
        b.length = s.number("length", std::nullopt, kPositive, "m", "0.18");
        if (b.shape == "bird_hemi" && !(b.length >= 2.0 * b.radius))
          s.fail_at("length",
                    fmt::format("must be at least 2 radius = {} m for a bird_hemi (a nose of "
                                "radius R, then a straight part), not {}",
                                2.0 * b.radius, b.length),
                    fmt::format("Set length >= 2 radius, e.g. length = {} (3 R)", 3.0 * b.radius));
        b.direction = s.vec2("direction", b.direction, "", "[0.0, -1.0]");
        if (!(norm(b.direction) > 0.0))
          s.fail_at("direction", "must not be the zero vector",
                    "Set direction to where the nose points, e.g. direction = [0.0, -1.0]");
      }
      b.velocity = s.vec2("velocity", b.velocity, "m/s", "[0.0, -10.0]");
      if (!(norm(b.velocity) <= kMaxSpeed))
        s.fail_at("velocity",
                  fmt::format("has a speed of {:.4g} m/s, more than {:g} m/s (100 km/s)",
                              norm(b.velocity), kMaxSpeed),
                  "Give the velocity in m/s, e.g. velocity = [0.0, -100.0]");
      def.bodies.push_back(std::move(b));
    }
    if (def.bodies.empty())
      throw InputError(doc.where("body"), "body", "the case has no [[body]]: there is no fluid",
                       "Add a [[body]] with name, shape, center and size");
  }

  /// A moving target needs a two-way scheme.
  void check_scheme(const Scope& s, const CaseDef& def) const {
    if (def.coupling.scheme != "one_way") return;
    for (const TargetDef& t : def.targets)
      if (t.moves())
        throw InputError(
            s.has("scheme") || s.exists() ? s.where("scheme") : t.where, "coupling.scheme",
            fmt::format("is \"one_way\"{}, but target '{}' (a {}, line {}) moves: a moving target "
                        "needs explicit, implicit or iqn_ils",
                        s.has("scheme") ? "" : " (the default)", t.name, t.type, t.where.line),
            "Set [coupling] scheme = \"implicit\" (or \"iqn_ils\"; \"explicit\" only for a "
            "target heavy against the fluid it moves)");
  }

  /// Each [[target]] by its type's registration: its keys, read and checked there, then the
  /// structure's own check of the definition, each problem at the key it names.
  void read_targets(const CaseDocument& doc, CaseDef& def) const {
    const TargetContext context{def.fluid.spacing, def.fluid.gravity};
    const std::vector<std::string_view> types = target_type_names();
    for (const Scope& s : doc.elements(table("target"))) {
      TargetDef t;
      t.where = s.where();
      t.name = s.name();
      t.type = s.choice("type", std::nullopt, types);
      const RegisteredTarget& type = *find_target_type(t.type);
      const std::string keys = fmt::format("a {} takes {}", t.type, fmt::join(type.keys, ", "));
      // Keys of the other types are errors, not silently ignored.
      for (const std::string& k : s.keys())
        if (k != "name" && k != "type" &&
            std::find(type.keys.begin(), type.keys.end(), k) == type.keys.end())
          s.fail_at(k, fmt::format("is not used by a {} target ({})", t.type, keys),
                    "Remove it, or set type to the target type it belongs to");
      t.def = type.read(s, context);
      if (std::optional<structure::DefProblem> problem = type.check(t.def)) {
        if (problem->field.empty()) s.fail(std::move(problem->problem), std::move(problem->fix));
        s.fail_at(problem->field, std::move(problem->problem), std::move(problem->fix));
      }
      def.targets.push_back(std::move(t));
    }
  }

  void read_probes(const CaseDocument& doc, CaseDef& def) const {
    for (const Scope& s : doc.elements(table("probe"))) {
      ProbeDef p;
      p.where = s.where();
      p.name = s.name();
      p.type = s.choice("type", p.type, {"point", "line", "front"});
      p.target = s.text("target", std::nullopt);
      const bool known = std::any_of(def.targets.begin(), def.targets.end(),
                                     [&](const TargetDef& t) { return t.name == p.target; });
      if (!known) {
        std::vector<std::string> names;
        for (const TargetDef& t : def.targets) names.push_back(t.name);
        s.fail_at("target",
                  fmt::format("names no target: '{}'; the targets are: {}", p.target,
                              names.empty() ? "(none)" : fmt::format("{}", fmt::join(names, ", "))),
                  "Set target to the name of a [[target]]");
      }
      const bool point = p.type != "line";  // a point or a front probe: at one place
      const std::string_view unused = point ? "times" : "at";
      if (s.has(unused))
        s.fail_at(unused, fmt::format("is not used by a {} probe", p.type),
                  "Remove it: a point or front probe takes `at`, a line probe `times`");
      if (point) {
        p.at = s.vec2("at", std::nullopt, "m", "[0.0, 0.0]");
      } else {
        if (!s.has("times")) s.missing("times", "[0.005]");
        const std::optional<std::vector<double>> times = s.try_numbers("times");
        const bool ok = times && !times->empty() &&
                        std::all_of(times->begin(), times->end(),
                                    [](double t) { return kNonNegative.contains(t); });
        if (!ok)
          s.fail_at(
              "times",
              fmt::format("must be a non-empty array of times >= 0 in s, not {}", s.show("times")),
              "Write e.g. times = [0.005]");
        p.times = *times;
      }
      def.probes.push_back(std::move(p));
    }
  }

  std::string source_;
  std::vector<TableSchema> schema_;
};

CaseDef read_case_text(const std::string& text, const std::string& source,
                       const std::string& default_name, const std::vector<std::string>& overrides) {
  std::vector<TableSchema> tables = schema();
  CaseDocument doc(text, source);
  for (const std::string& o : overrides) doc.apply_override(o, tables);
  CaseDef def = Reader(source, std::move(tables)).read(doc, default_name);
  def.overrides = overrides;
  return def;
}

}  // namespace

CaseDef read_case_file(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides) {
  const std::string name = path.string();
  const std::string fix = "Check the path; `gannet run` with no case file runs the default case";
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError({name, 0}, "", fmt::format("cannot open the case file: {}", ec.message()),
                     ec == std::errc::too_many_symbolic_link_levels
                         ? "A symbolic link on the path points, through others, back at itself: "
                           "fix the link"
                         : fix);
  if (!std::filesystem::exists(status)) {
    const bool dangling = std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec));
    throw InputError({name, 0}, "",
                     dangling ? "the case file is a symbolic link to a file that does not exist"
                              : "no such case file",
                     fix);
  }
  if (!std::filesystem::is_regular_file(status))
    throw InputError({name, 0}, "",
                     std::filesystem::is_directory(status) ? "is a folder, not a case file"
                                                           : "the case file is not a regular file",
                     fix);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError({name, 0}, "",
                     fmt::format("cannot read the case file: {}", std::strerror(errno)),
                     "Check its permissions");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw InputError({name, 0}, "", "cannot read the case file: a read error", "Check the disk");
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError({name, 0}, "", "the case file is empty",
                     "Write a case into it: cases/jet_plate.toml is a complete, commented example");
  return read_case_text(text.str(), name, path.stem().string(), overrides);
}

CaseDef read_case_string(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides) {
  return read_case_text(text, source, "default", overrides);
}

std::string provenance_comment(const CaseDef& def) {
  std::string text = fmt::format("# Run by {}\n", version_line());
  for (const std::string& o : def.overrides) text += fmt::format("# --set {}\n", o);
  return text;
}

std::string to_toml(const CaseDef& def) {
  const fluid::FluidDef& f = def.fluid;
  TomlWriter w;
  w.raw(fmt::format("# gannet case {}, every value explicit, read from {}. SI units.\n",
                    toml_quoted(def.name), toml_quoted(def.source)));
  w.table("[case]");
  w.line("name", toml_quoted(def.name));
  if (!def.description.empty()) w.line("description", toml_quoted(def.description));
  w.table("[fluid]");
  w.line("model", quoted_word(kModelWords, f.model), "incompressible or weakly_compressible");
  w.line("density", toml_number(f.density), "kg/m^3");
  w.line("sound_speed", toml_number(f.sound_speed), "m/s, weakly compressible");
  w.line("tait_exponent", toml_number(f.tait_exponent), "weakly compressible");
  w.line("viscosity", toml_number(f.viscosity), "Pa s");
  w.line("gravity", toml_vec(f.gravity), "m/s^2");
  w.line("spacing", toml_number(f.spacing), "h, m");
  w.line("alpha", toml_number(f.alpha), "multiple of h");
  w.line("omega", toml_number(f.omega));
  w.line("gamma", toml_number(f.gamma), "multiple of h");
  w.line("contact_distance", toml_number(f.contact_distance), "multiple of h");
  w.line("initial_contact_distance", toml_number(f.initial_contact_distance),
         "multiple of h, the first mesh's");
  w.line("mass_correction", toml_number(f.mass_correction),
         "fraction of the volume error restored per step");
  w.line("scaling_velocity",
         def.scaling_velocity_auto ? "\"auto\"" : toml_number(f.scaling_velocity), "m/s");
  w.line("wall_condition", quoted_word(kWallWords, f.wall_condition));
  w.table("[solver]");
  w.line("picard_tolerance", toml_number(f.picard_tolerance));
  w.line("picard_max_iterations", fmt::format("{}", f.picard_max_iterations));
  w.line("pspg_tau", quoted_word(kTauWords, f.pspg_tau),
         "PSPG tau: paper h_e/(2U), or tezduyar bounded by dt");
  w.line("pspg_surface", quoted_word(kSurfaceWords, f.pspg_surface),
         "PSPG at the free surface: conservative (none there) or paper (everywhere)");
  w.line("linear_solver", quoted_word(kSolverWords, f.linear_solver));
  auto number_or_auto = [](const std::optional<double>& v) {
    return v ? toml_number(*v) : std::string("\"auto\"");
  };
  w.table("[time]");
  w.line("dt", number_or_auto(def.time.dt), "s");
  w.line("end", number_or_auto(def.time.end), "s");
  w.line("max_retries", fmt::format("{}", def.time.max_retries));
  w.line("hold_steps", fmt::format("{}", def.time.hold_steps));
  w.table("[domain]");
  w.line("box",
         def.domain_auto ? "\"auto\""
                         : fmt::format("[{}, {}]", toml_vec(f.domain.lo), toml_vec(f.domain.hi)),
         "m");
  w.table("[coupling]");
  w.line("scheme", toml_quoted(def.coupling.scheme));
  w.line("omega", toml_number(def.coupling.omega), "implicit, iqn_ils: first relaxation");
  w.line("tolerance", toml_number(def.coupling.tolerance),
         "implicit, iqn_ils: relative interface residual");
  w.line("max_iterations", fmt::format("{}", def.coupling.max_iterations), "implicit, iqn_ils");
  w.line("reuse", fmt::format("{}", def.coupling.reuse), "iqn_ils: past steps reused");
  w.table("[output]");
  w.line("vtk_interval", toml_number(def.output.vtk_interval), "s");
  w.line("checkpoint_interval", number_or_auto(def.output.checkpoint_interval),
         "s of simulated time; 0: only on SIGTERM or SIGINT and at the end");
  w.line("progress", toml_bool(def.output.progress));
  w.line("render", toml_bool(def.output.render));
  w.line("render_field", toml_quoted(def.output.render_field), "pressure, velocity or fragment");
  w.line("render_every", fmt::format("{}", def.output.render_every), "every N-th VTK frame");
  for (const BodyDef& b : def.bodies) {
    w.table("[[body]]");
    w.line("name", toml_quoted(b.name));
    w.line("shape", toml_quoted(b.shape));
    if (b.shape == "rectangle") {
      w.line("center", toml_vec(b.center), "m");
      w.line("size", toml_vec(b.size), "m");
    } else {
      w.line("tip", toml_vec(b.tip), "m");
      w.line("radius", toml_number(b.radius), "m");
      w.line("length", toml_number(b.length), "m");
      w.line("direction", toml_vec(b.direction));
    }
    w.line("velocity", toml_vec(b.velocity), "m/s");
  }
  for (const TargetDef& t : def.targets) {
    w.table("[[target]]");
    w.line("name", toml_quoted(t.name));
    w.line("type", toml_quoted(t.type));
    find_target_type(t.type)->write(t.def, w);
  }
  for (const ProbeDef& p : def.probes) {
    w.table("[[probe]]");
    w.line("name", toml_quoted(p.name));
    w.line("type", toml_quoted(p.type));
    w.line("target", toml_quoted(p.target));
    if (p.type != "line") {
      w.line("at", toml_vec(p.at), "m");
    } else {
      std::vector<std::string> times;
      for (const double t : p.times) times.push_back(toml_number(t));
      w.line("times", fmt::format("[{}]", fmt::join(times, ", ")), "s");
    }
  }
  return w.text();
}

}  // namespace gannet::cases