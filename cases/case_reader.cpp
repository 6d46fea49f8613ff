#include "cases/case_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include <toml++/toml.h>

#include "cases/scenario.hpp"
#include "structure/rigid_leading_edge.hpp"

namespace gannet::cases {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// The schema: every table and its keys. Anything else in a case file is an error.

struct TableSchema {
  std::string_view name;
  bool is_array;  // [[name]], addressed by --set name.<element name>.<key>
  std::vector<std::string_view> keys;
};

const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> tables = {
      {"case", false, {"name", "description"}},
      {"fluid",
       false,
       {"density", "viscosity", "gravity", "spacing", "alpha", "omega", "gamma", "contact_distance",
        "mass_correction", "scaling_velocity", "wall_condition"}},
      {"solver", false, {"picard_tolerance", "picard_max_iterations", "linear_solver"}},
      {"time", false, {"dt", "end", "max_retries", "hold_steps"}},
      {"domain", false, {"box"}},
      {"coupling", false, {"scheme", "omega", "tolerance", "max_iterations", "reuse"}},
      {"output", false, {"vtk_interval", "progress", "render", "render_field", "render_every"}},
      {"body",
       true,
       {"name", "shape", "center", "size", "tip", "radius", "length", "direction", "velocity"}},
      {"target",
       true,
       {"name", "type", "start", "end", "nose", "degree", "straight", "node_spacing",
        // rigid_body
        "mount", "shape", "center", "size", "angle", "outline", "density", "mass", "inertia",
        "hinge", "rotational_stiffness", "rotational_damping", "kx", "ky", "cx", "cy", "lock_x",
        "lock_y", "lock_rotation", "initial_rotation", "initial_displacement", "initial_velocity",
        "initial_angular_velocity",
        // elastic_beam
        "thickness", "youngs_modulus", "poisson_ratio", "plane_strain", "elements",
        "start_condition", "end_condition", "rayleigh_alpha", "rayleigh_beta",
        // rigid_body and elastic_beam
        "gravity", "monitor"}},
      {"probe", true, {"name", "type", "target", "at", "times"}},
  };
  return tables;
}

const TableSchema* find_table(std::string_view name) {
  for (const TableSchema& t : schema())
    if (t.name == name) return &t;
  return nullptr;
}

bool has_key(const TableSchema& t, std::string_view key) {
  return std::find(t.keys.begin(), t.keys.end(), key) != t.keys.end();
}

std::string header_of(const TableSchema& t) {
  return t.is_array ? fmt::format("[[{}]]", t.name) : fmt::format("[{}]", t.name);
}

std::string table_names() {
  std::vector<std::string> names;
  for (const TableSchema& t : schema()) names.push_back(header_of(t));
  return fmt::format("{}", fmt::join(names, ", "));
}

/// A node as TOML text, for messages.
std::string show(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

std::optional<double> as_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

std::string_view element_name(const toml::node& element) {
  const toml::table* t = element.as_table();
  const toml::node* name = t ? t->get("name") : nullptr;
  const auto* s = name ? name->as_string() : nullptr;
  return s ? std::string_view(s->get()) : std::string_view();
}

// ---------------------------------------------------------------------------------------------
// --set PATH=VALUE

void apply_override(toml::table& root, const std::string& text) {
  const SourceLocation where{"--set " + text, 0};
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(where, "", "is not of the form PATH=VALUE",
                     "Write e.g. --set fluid.spacing=5e-4 or --set body.jet.velocity=[0,-100]");
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);

  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t dot = path.find('.', begin);
    parts.push_back(path.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  const TableSchema* table = find_table(parts[0]);
  if (table == nullptr)
    throw InputError(where, path,
                     fmt::format("no such table [{}]; the tables are: {}", parts[0], table_names()),
                     "Start PATH with one of these tables, e.g. fluid.spacing");
  const std::size_t depth = table->is_array ? 3 : 2;
  if (parts.size() != depth)
    throw InputError(where, path,
                     fmt::format("must have {} parts, {}", depth,
                                 table->is_array ? fmt::format("{}.<name>.<key>", table->name)
                                                 : fmt::format("{}.<key>", table->name)),
                     table->is_array ? "Address an array of tables by its name, e.g. "
                                       "body.jet.velocity=[0,-100]"
                                     : "Write e.g. fluid.spacing=5e-4");
  const std::string& key = parts.back();
  if (!has_key(*table, key))
    throw InputError(where, path,
                     fmt::format("no such key '{}'; the keys of {} are: {}", key, header_of(*table),
                                 fmt::join(table->keys, ", ")),
                     "Use one of these keys");

  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view("v = " + value), std::string_view(where.file));
  } catch (const toml::parse_error& e) {
    const bool word = !value.empty() && std::isalpha(static_cast<unsigned char>(value[0])) &&
                      value.find_first_not_of(
                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                          std::string::npos;
    throw InputError(where, path,
                     fmt::format("the value {} is not valid TOML ({})", value, e.description()),
                     word ? fmt::format("A string must be quoted, for the shell too: "
                                        "--set '{}=\"{}\"'",
                                        path, value)
                          : "Write the value in TOML syntax: a number (5e-4), an array "
                            "([0.0, -100.0]), true or false, or a quoted string (\"auto\")");
  }
  if (parsed.size() != 1)
    throw InputError(where, path, fmt::format("the value {} is more than one TOML value", value),
                     "Give a single value");

  toml::table* target = nullptr;
  toml::node* node = root.get(parts[0]);
  if (!table->is_array) {
    if (node == nullptr) {
      root.insert(parts[0], toml::table{});
      node = root.get(parts[0]);
    }
    target = node->as_table();
    if (target == nullptr)
      throw InputError(where, path, fmt::format("'{}' in the case is not a table", parts[0]),
                       fmt::format("Write it as a [{}] section", parts[0]));
  } else {
    std::vector<std::string> names;
    if (toml::array* elements = node ? node->as_array() : nullptr) {
      for (toml::node& element : *elements) {
        if (element_name(element) == parts[1]) target = element.as_table();
        names.emplace_back(element_name(element));
      }
    }
    if (target == nullptr)
      throw InputError(
          where, path,
          fmt::format("no {} named '{}'; the {} names are: {}", table->name, parts[1],
                      header_of(*table),
                      names.empty() ? "(none)" : fmt::format("{}", fmt::join(names, ", "))),
          fmt::format("Use the name of an existing {}", header_of(*table)));
  }
  // Moving the node keeps its source, "--set ...", which locates any later error in it.
  parsed.get("v")->visit([&](auto&& v) { target->insert_or_assign(key, std::move(v)); });
}

// ---------------------------------------------------------------------------------------------
// TOML -> CaseDef, checking every value once.

/// An accepted interval of numbers, described in messages.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const {
    if (lo == 0.0 && hi == kInf) return lo_open ? "a positive number" : "a number >= 0";
    if (lo == -kInf && hi == kInf) return "a number";
    return fmt::format("a number in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  }
};
constexpr Range kPositive{0.0, kInf, true, false};
constexpr Range kNonNegative{0.0, kInf, false, false};
constexpr Range kUnitOpen{0.0, 1.0, true, true};
constexpr Range kUnitClosed{0.0, 1.0, false, false};

std::string in_unit(std::string_view unit) {
  return unit.empty() ? "" : fmt::format(" in {}", unit);
}

/// A table being read: where it is, and how its keys are named in messages.
struct Scope {
  const toml::table* table = nullptr;  // nullptr when the case has no such table
  const toml::node* anchor = nullptr;  // where to point when a key is missing
  std::string prefix;                  // "fluid", "body.jet"
  std::string header;                  // "[fluid]", "[[body]] 'jet'"
  const toml::node* get(std::string_view key) const { return table ? table->get(key) : nullptr; }
  std::string dotted(std::string_view key) const { return fmt::format("{}.{}", prefix, key); }
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  CaseDef read(const toml::table& root, const std::string& default_name) const {
    check_top_level(root);
    CaseDef def;
    def.source = source_;
    read_case(scope(root, "case"), def, default_name);
    read_fluid(scope(root, "fluid"), def);
    read_solver(scope(root, "solver"), def.fluid);
    read_time(scope(root, "time"), def.time);
    read_domain(scope(root, "domain"), def);
    read_coupling(scope(root, "coupling"), def.coupling);
    read_output(scope(root, "output"), def.output);
    read_bodies(root, def);
    read_targets(root, def);
    check_scheme(scope(root, "coupling"), def);
    read_probes(root, def);
    return def;
  }

 private:
  SourceLocation where(const toml::node* n) const {
    if (n == nullptr) return {source_, 0};
    const toml::source_region& src = n->source();
    if (src.path && src.path->rfind("--set ", 0) == 0) return {*src.path, 0};
    return {source_, static_cast<int>(src.begin.line)};
  }

  [[noreturn]] void fail(const toml::node* n, const std::string& key, std::string problem,
                         std::string fix) const {
    throw InputError(where(n), key, std::move(problem), std::move(fix));
  }

  /// Fails at the key's value when it is present, else at its table.
  [[noreturn]] void fail_at(const Scope& s, std::string_view key, std::string problem,
                            std::string fix) const {
    const toml::node* n = s.get(key);
    fail(n ? n : s.anchor, s.dotted(key), std::move(problem), std::move(fix));
  }

  [[noreturn]] void missing(const Scope& s, std::string_view key, std::string_view example) const {
    fail(s.anchor, s.dotted(key), fmt::format("is required but missing from {}", s.header),
         fmt::format("Add {} = {} to {}", key, example, s.header));
  }

  void check_top_level(const toml::table& root) const {
    for (auto&& [key, node] : root) {
      const TableSchema* t = find_table(key.str());
      if (t == nullptr)
        fail(&node, std::string(key.str()),
             fmt::format("{}; the tables are: {}",
                         node.is_table() ? fmt::format("unknown table [{}]", key.str())
                                         : fmt::format("unknown top-level key '{}'", key.str()),
                         table_names()),
             "Remove it or fix its spelling");
      if (t->is_array && !node.is_array_of_tables())
        fail(&node, std::string(key.str()),
             fmt::format("must be an array of tables [[{}]]", key.str()),
             fmt::format("Write each {} in its own [[{}]] section", key.str(), key.str()));
      if (!t->is_array && !node.is_table())
        fail(&node, std::string(key.str()),
             fmt::format("must be a table [{}], not {}", key.str(), show(node)),
             fmt::format("Write it as a [{}] section", key.str()));
    }
  }

  void check_keys(const Scope& s, const TableSchema& t) const {
    for (auto&& [key, node] : *s.table)
      if (!has_key(t, key.str()))
        fail(&node, s.dotted(key.str()),
             fmt::format("unknown key '{}'; the keys of {} are: {}", key.str(), header_of(t),
                         fmt::join(t.keys, ", ")),
             "Remove it or fix its spelling");
  }

  Scope scope(const toml::table& root, std::string_view name) const {
    const TableSchema& t = *find_table(name);
    Scope s{root.get_as<toml::table>(name), root.get(name), std::string(name), header_of(t)};
    if (s.table) check_keys(s, t);
    return s;
  }

  /// The elements of [[name]], each named by its `name` key (unique, required).
  std::vector<Scope> elements(const toml::table& root, std::string_view name) const {
    std::vector<Scope> scopes;
    const auto* array = root.get_as<toml::array>(name);
    if (array == nullptr) return scopes;
    std::map<std::string, int> lines;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = *array->get(i);
      Scope s{element.as_table(), &element, fmt::format("{}[{}]", name, i),
              fmt::format("the [[{}]] at line {}", name, where(&element).line)};
      const std::string id = text(s, "name", std::nullopt);
      if (id.empty() || id.find('.') != std::string::npos)
        fail_at(s, "name", fmt::format("must be a non-empty name without dots, not '{}'", id),
                fmt::format("Give a name such as \"a\"; it is addressed by --set {}.<name>.<key>",
                            name));
      s.prefix = fmt::format("{}.{}", name, id);
      if (const auto [it, added] = lines.emplace(id, where(&element).line); !added)
        fail_at(s, "name",
                fmt::format("'{}' names two [[{}]] (the other at line {})", id, name, it->second),
                fmt::format("Give each [[{}]] a unique name", name));
      s.header = fmt::format("[[{}]] '{}'", name, id);
      check_keys(s, *find_table(name));
      scopes.push_back(std::move(s));
    }
    return scopes;
  }

  // Typed values. `fallback` is the default; std::nullopt makes the key required.

  double number(const Scope& s, std::string_view key, std::optional<double> fallback, Range r,
                std::string_view unit, std::string_view example) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) {
      if (fallback) return *fallback;
      missing(s, key, example);
    }
    const std::optional<double> v = as_double(*n);
    if (!v || !r.contains(*v))
      fail(n, s.dotted(key),
           fmt::format("must be {}{}, not {}", r.describe(), in_unit(unit), show(*n)),
           fmt::format("Set {} to {}, e.g. {} = {}", key, r.describe(), key, example));
    return *v;
  }

  /// A number, or "auto" (the default) as std::nullopt.
  std::optional<double> number_or_auto(const Scope& s, std::string_view key, Range r,
                                       std::string_view unit, std::string_view example) const {
    const toml::node* n = s.get(key);
    if (n == nullptr || n->value<std::string_view>() == "auto") return std::nullopt;
    const std::optional<double> v = as_double(*n);
    if (!v || !r.contains(*v))
      fail(n, s.dotted(key),
           fmt::format("must be {}{} or \"auto\", not {}", r.describe(), in_unit(unit), show(*n)),
           fmt::format("Set {} to {}, e.g. {} = {}, or to \"auto\"", key, r.describe(), key,
                       example));
    return v;
  }

  int integer(const Scope& s, std::string_view key, int fallback, int lo,
              std::string_view example) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) return fallback;
    const auto* i = n->as_integer();
    if (i == nullptr || i->get() < lo || i->get() > INT_MAX)
      fail(n, s.dotted(key), fmt::format("must be an integer >= {}, not {}", lo, show(*n)),
           fmt::format("Set e.g. {} = {}", key, example));
    return static_cast<int>(i->get());
  }

  bool boolean(const Scope& s, std::string_view key, bool fallback) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) return fallback;
    if (!n->is_boolean())
      fail(n, s.dotted(key), fmt::format("must be true or false, not {}", show(*n)),
           fmt::format("Set {} = true or {} = false", key, key));
    return n->as_boolean()->get();
  }

  std::string text(const Scope& s, std::string_view key,
                   std::optional<std::string> fallback) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) {
      if (fallback) return *fallback;
      missing(s, key, "\"...\"");
    }
    if (!n->is_string())
      fail(n, s.dotted(key), fmt::format("must be a string, not {}", show(*n)),
           fmt::format("Quote it: {} = \"...\"", key));
    return n->as_string()->get();
  }

  std::string choice(const Scope& s, std::string_view key, std::optional<std::string> fallback,
                     const std::vector<std::string_view>& allowed) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) {
      if (fallback) return *fallback;
      missing(s, key, fmt::format("\"{}\"", allowed.front()));
    }
    const std::optional<std::string_view> v = n->value<std::string_view>();
    if (!v || std::find(allowed.begin(), allowed.end(), *v) == allowed.end())
      fail(n, s.dotted(key),
           fmt::format("must be \"{}\", not {}", fmt::join(allowed, "\" or \""), show(*n)),
           fmt::format("Set e.g. {} = \"{}\"", key, allowed.front()));
    return std::string(*v);
  }

  Vec2 vec2(const Scope& s, std::string_view key, std::optional<Vec2> fallback,
            std::string_view unit, std::string_view example) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) {
      if (fallback) return *fallback;
      missing(s, key, example);
    }
    const toml::array* a = n->as_array();
    std::optional<double> x, y;
    if (a && a->size() == 2) {
      x = as_double(*a->get(0));
      y = as_double(*a->get(1));
    }
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
      fail(n, s.dotted(key),
           fmt::format("must be an array of 2 numbers{}, not {}", in_unit(unit), show(*n)),
           fmt::format("Write it as {} = {}", key, example));
    return {*x, *y};
  }

  /// An array of points [[x, y], ...], each a 2-array of finite numbers; at least `min_count`.
  std::vector<Vec2> points(const Scope& s, std::string_view key, std::size_t min_count,
                           std::string_view unit, std::string_view example) const {
    const toml::node* n = s.get(key);
    if (n == nullptr) {
      if (min_count == 0) return {};
      missing(s, key, example);
    }
    const toml::array* a = n->as_array();
    if (a == nullptr)
      fail(n, s.dotted(key),
           fmt::format("must be an array of points [x, y]{}, not {}", in_unit(unit), show(*n)),
           fmt::format("Write it as {} = {}", key, example));
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const toml::array* xy = e.as_array();
      std::optional<double> x, y;
      if (xy && xy->size() == 2) {
        x = as_double(*xy->get(0));
        y = as_double(*xy->get(1));
      }
      if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
        fail(&e, s.dotted(key),
             fmt::format("point {} must be an array of 2 numbers{}, not {}", i + 1, in_unit(unit),
                         show(e)),
             fmt::format("Write each point as [x, y], e.g. {} = {}", key, example));
      out.push_back({*x, *y});
    }
    return out;
  }

  // The tables.

  void read_case(const Scope& s, CaseDef& def, const std::string& default_name) const {
    def.name = text(s, "name", default_name);
    if (def.name.empty())
      fail_at(s, "name", "must not be empty", "Give the case a name, e.g. name = \"jet_plate\"");
    def.description = text(s, "description", "");
  }

  void read_fluid(const Scope& s, CaseDef& def) const {
    fluid::FluidDef& f = def.fluid;
    f.density = number(s, "density", f.density, kPositive, "kg/m^3", "1000.0");
    f.viscosity = number(s, "viscosity", f.viscosity, kPositive, "Pa s", "1.0e-3");
    f.gravity = vec2(s, "gravity", f.gravity, "m/s^2", "[0.0, -9.81]");
    f.spacing = number(s, "spacing", std::nullopt, kPositive, "m", "1.0e-3");
    f.alpha = number(s, "alpha", f.alpha, kPositive, "multiples of h", "1.2");
    f.omega = number(s, "omega", f.omega, kPositive, "", "0.5");
    f.gamma = number(s, "gamma", f.gamma, kUnitOpen, "multiples of h", "0.5");
    const Range below_alpha{0.0, f.alpha, true, true};
    f.contact_distance =
        number(s, "contact_distance", f.contact_distance, kPositive, "multiples of h", "0.4");
    if (!below_alpha.contains(f.contact_distance))
      fail(s.get("contact_distance") ? s.get("contact_distance") : s.get("alpha"),
           s.dotted("contact_distance"),
           fmt::format("must be {} (below alpha = {}), not {}", below_alpha.describe(), f.alpha,
                       f.contact_distance),
           "Set contact_distance below alpha, e.g. contact_distance = 0.4 with alpha = 1.2");
    f.mass_correction = number(s, "mass_correction", f.mass_correction, kUnitClosed, "", "0.2");
    const std::optional<double> u = number_or_auto(s, "scaling_velocity", kPositive, "m/s", "10.0");
    def.scaling_velocity_auto = !u.has_value();
    f.scaling_velocity = u.value_or(0.0);
    f.wall_condition = choice(s, "wall_condition", "no_slip", {"no_slip", "free_slip"}) == "no_slip"
                           ? fluid::WallCondition::no_slip
                           : fluid::WallCondition::free_slip;
  }

  void read_solver(const Scope& s, fluid::FluidDef& f) const {
    f.picard_tolerance = number(s, "picard_tolerance", f.picard_tolerance, kUnitOpen, "", "1.0e-6");
    f.picard_max_iterations = integer(s, "picard_max_iterations", f.picard_max_iterations, 1, "10");
    f.linear_solver = choice(s, "linear_solver", "fgmres", {"umfpack", "fgmres"}) == "umfpack"
                          ? fluid::LinearSolverKind::umfpack
                          : fluid::LinearSolverKind::fgmres;
  }

  void read_time(const Scope& s, TimeDef& t) const {
    t.dt = number_or_auto(s, "dt", kPositive, "s", "1.0e-5");
    t.end = number_or_auto(s, "end", kPositive, "s", "0.02");
    t.max_retries = integer(s, "max_retries", t.max_retries, 0, "4");
    t.hold_steps = integer(s, "hold_steps", t.hold_steps, 0, "4");
  }

  void read_domain(const Scope& s, CaseDef& def) const {
    const toml::node* n = s.get("box");
    def.domain_auto = n == nullptr || n->value<std::string_view>() == "auto";
    if (def.domain_auto) return;
    const toml::array* a = n->as_array();
    std::optional<Vec2> lo, hi;
    auto corner = [](const toml::node* c) -> std::optional<Vec2> {
      const toml::array* xy = c ? c->as_array() : nullptr;
      if (!xy || xy->size() != 2) return std::nullopt;
      const std::optional<double> x = as_double(*xy->get(0)), y = as_double(*xy->get(1));
      if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) return std::nullopt;
      return Vec2{*x, *y};
    };
    if (a && a->size() == 2) {
      lo = corner(a->get(0));
      hi = corner(a->get(1));
    }
    const std::string fix =
        "Write box = [[xmin, ymin], [xmax, ymax]] in m, e.g. "
        "box = [[-0.3, -0.2], [0.3, 0.3]], or box = \"auto\"";
    if (!lo || !hi)
      fail(n, "domain.box",
           fmt::format("must be [[xmin, ymin], [xmax, ymax]] in m or \"auto\", not {}", show(*n)),
           fix);
    if (!(lo->x < hi->x && lo->y < hi->y))
      fail(n, "domain.box", fmt::format("must have xmin < xmax and ymin < ymax, not {}", show(*n)),
           fix);
    def.fluid.domain = {*lo, *hi};
  }

  void read_coupling(const Scope& s, CouplingDef& c) const {
    c.scheme = choice(s, "scheme", c.scheme, {"one_way", "explicit", "implicit", "iqn_ils"});
    c.omega = number(s, "omega", c.omega, Range{0.0, 1.0, true, false}, "", "0.5");
    c.tolerance = number(s, "tolerance", c.tolerance, kUnitOpen, "", "1.0e-6");
    c.max_iterations = integer(s, "max_iterations", c.max_iterations, 1, "20");
    c.reuse = integer(s, "reuse", c.reuse, 0, "5");
  }

  void read_output(const Scope& s, OutputDef& o) const {
    o.vtk_interval = number(s, "vtk_interval", o.vtk_interval, kNonNegative, "s", "1.0e-3");
    o.progress = boolean(s, "progress", o.progress);
    o.render = boolean(s, "render", o.render);
    o.render_field = choice(s, "render_field", o.render_field, {"pressure", "velocity", "fragment"});
    o.render_every = integer(s, "render_every", o.render_every, 1, "2");
  }

  /// The keys of each body shape, for messages.
  static std::string shape_keys(const std::string& shape) {
    return shape == "rectangle" ? "a rectangle body takes center and size"
                                : fmt::format("a {} body takes tip, radius, length and optionally "
                                              "direction",
                                              shape);
  }

  void read_bodies(const toml::table& root, CaseDef& def) const {
    for (const Scope& s : elements(root, "body")) {
      BodyDef b;
      b.where = where(s.anchor);
      b.name = s.prefix.substr(std::string_view("body.").size());
      b.shape = choice(s, "shape", std::nullopt, {"rectangle", "bird_hemi", "bird_flat"});
      const bool rectangle = b.shape == "rectangle";
      const std::string keys = shape_keys(b.shape);
      // Keys of the other shapes are errors, not silently ignored.
      for (std::string_view key : rectangle ? std::vector<std::string_view>{"tip", "radius", "length",
                                                                            "direction"}
                                            : std::vector<std::string_view>{"center", "size"})
        if (s.get(key))
          fail_at(s, key, fmt::format("is not used by a {} body ({})", b.shape, keys),
                  fmt::format("Remove it: {}", keys));
      // A missing key: the message names the keys the shape needs.
      auto need = [&](std::string_view key, std::string_view example) {
        if (s.get(key) == nullptr)
          fail(s.anchor, s.dotted(key),
               fmt::format("is required but missing from {} ({})", s.header, keys),
               fmt::format("Add {} = {} to {}", key, example, s.header));
      };
      if (rectangle) {
        need("center", "[0.0, 0.051]");
        need("size", "[0.020, 0.100]");
        b.center = vec2(s, "center", std::nullopt, "m", "[0.0, 0.051]");
        b.size = vec2(s, "size", std::nullopt, "m", "[0.020, 0.100]");
        if (!(b.size.x > 0.0 && b.size.y > 0.0))
          fail_at(s, "size",
                  fmt::format("must be positive (width, height) in m, not {}", show(*s.get("size"))),
                  "Set size = [width, height], e.g. size = [0.020, 0.100]");
      } else {
        need("tip", "[0.0, 0.075]");
        need("radius", "0.06");
        need("length", b.shape == "bird_hemi" ? "0.18" : "0.16712");
        b.tip = vec2(s, "tip", std::nullopt, "m", "[0.0, 0.075]");
        b.radius = number(s, "radius", std::nullopt, kPositive, "m", "0.06");
        b.length = number(s, "length", std::nullopt, kPositive, "m", "0.18");
        if (b.shape == "bird_hemi" && !(b.length >= 2.0 * b.radius))
          fail_at(s, "length",
                  fmt::format("must be at least 2 radius = {} m for a bird_hemi (a nose of "
                              "radius R, then a straight part), not {}",
                              2.0 * b.radius, b.length),
                  fmt::format("Set length >= 2 radius, e.g. length = {} (3 R)", 3.0 * b.radius));
        b.direction = vec2(s, "direction", b.direction, "", "[0.0, -1.0]");
        if (!(norm(b.direction) > 0.0))
          fail_at(s, "direction", "must not be the zero vector",
                  "Set direction to where the nose points, e.g. direction = [0.0, -1.0]");
      }
      b.velocity = vec2(s, "velocity", b.velocity, "m/s", "[0.0, -10.0]");
      def.bodies.push_back(std::move(b));
    }
    if (def.bodies.empty())
      throw InputError(where(root.get("body")), "body",
                       "the case has no [[body]]: there is no fluid",
                       "Add a [[body]] with name, shape, center and size");
  }

  /// A moving target needs a two-way scheme.
  void check_scheme(const Scope& s, const CaseDef& def) const {
    if (def.coupling.scheme != "one_way") return;
    for (const TargetDef& t : def.targets)
      if (t.moves()) {
        const toml::node* n = s.get("scheme") ? s.get("scheme") : s.anchor;
        throw InputError(
            n ? where(n) : t.where, "coupling.scheme",
            fmt::format("is \"one_way\"{}, but target '{}' (a {}, line {}) moves: a moving target "
                        "needs explicit, implicit or iqn_ils",
                        s.get("scheme") ? "" : " (the default)", t.name, t.type, t.where.line),
            "Set [coupling] scheme = \"implicit\" (or \"iqn_ils\"; \"explicit\" only for a "
            "target heavy against the fluid it moves)");
      }
  }

  /// The keys each target type takes, besides name and type.
  static const std::vector<std::string_view>& target_keys(const std::string& type) {
    static const std::map<std::string, std::vector<std::string_view>, std::less<>> keys = {
        {"rigid_plate", {"start", "end", "node_spacing"}},
        {"rigid_leading_edge", {"nose", "degree", "straight", "node_spacing"}},
        {"rigid_body",
         {"mount", "shape", "center", "size", "angle", "outline", "density", "mass", "inertia",
          "hinge", "rotational_stiffness", "rotational_damping", "kx", "ky", "cx", "cy", "lock_x",
          "lock_y", "lock_rotation", "gravity", "node_spacing", "initial_rotation",
          "initial_displacement", "initial_velocity", "initial_angular_velocity", "monitor"}},
        {"elastic_beam",
         {"start", "end", "thickness", "density", "youngs_modulus", "poisson_ratio", "plane_strain",
          "elements", "start_condition", "end_condition", "rayleigh_alpha", "rayleigh_beta",
          "gravity", "node_spacing", "monitor"}},
    };
    return keys.at(type);
  }

  void read_targets(const toml::table& root, CaseDef& def) const {
    for (const Scope& s : elements(root, "target")) {
      TargetDef t;
      t.where = where(s.anchor);
      t.name = s.prefix.substr(std::string_view("target.").size());
      t.type = choice(s, "type", std::nullopt,
                      {"rigid_plate", "rigid_leading_edge", "rigid_body", "elastic_beam"});
      const std::vector<std::string_view>& allowed = target_keys(t.type);
      const std::string keys = fmt::format("a {} takes {}", t.type, fmt::join(allowed, ", "));
      // Keys of the other types are errors, not silently ignored.
      for (auto&& [key, node] : *s.table) {
        const std::string_view k = key.str();
        if (k != "name" && k != "type" && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
          fail_at(s, k, fmt::format("is not used by a {} target ({})", t.type, keys),
                  fmt::format("Remove it, or set type to the target type it belongs to"));
      }
      if (s.get("node_spacing"))
        t.node_spacing = number(s, "node_spacing", std::nullopt, kPositive, "m", "1.0e-3");
      if (t.type == "rigid_plate") {
        t.start = vec2(s, "start", std::nullopt, "m", "[-0.1, 0.0]");
        t.end = vec2(s, "end", std::nullopt, "m", "[0.1, 0.0]");
        if (t.start.x == t.end.x && t.start.y == t.end.y)
          fail_at(s, "end", "is the same point as start", "Give the plate two distinct ends");
      } else if (t.type == "rigid_leading_edge") {
        read_leading_edge(s, def, t);
      } else {
        if (s.get("gravity")) t.gravity = vec2(s, "gravity", std::nullopt, "m/s^2", "[0.0, -9.81]");
        t.monitors = read_monitors(s);
        if (t.type == "rigid_body")
          read_rigid_body(s, t);
        else
          read_elastic_beam(s, t);
        try_build(s, def, t);
      }
      def.targets.push_back(std::move(t));
    }
  }

  /// [[target.monitor]]: name (unique in the target, non-empty, without dots) and at.
  std::vector<MonitorDef> read_monitors(const Scope& s) const {
    std::vector<MonitorDef> monitors;
    const toml::node* n = s.get("monitor");
    if (n == nullptr) return monitors;
    if (!n->is_array_of_tables())
      fail(n, s.dotted("monitor"), fmt::format("must be an array of tables [[target.monitor]], not {}", show(*n)),
           "Write each monitor in its own [[target.monitor]] section after its [[target]], with "
           "name and at");
    std::map<std::string, int> lines;
    const toml::array& array = *n->as_array();
    for (std::size_t i = 0; i < array.size(); ++i) {
      const toml::node& element = *array.get(i);
      Scope m{element.as_table(), &element, s.dotted(fmt::format("monitor[{}]", i)),
              fmt::format("the [[target.monitor]] of {} at line {}", s.header, where(&element).line)};
      for (auto&& [key, node] : *m.table)
        if (key.str() != "name" && key.str() != "at")
          fail(&node, m.dotted(key.str()),
               fmt::format("unknown key '{}'; the keys of [[target.monitor]] are: name, at", key.str()),
               "Remove it or fix its spelling");
      MonitorDef d;
      d.where = where(&element);
      d.name = text(m, "name", std::nullopt);
      if (d.name.empty() || d.name.find('.') != std::string::npos)
        fail_at(m, "name", fmt::format("must be a non-empty name without dots, not '{}'", d.name),
                "Give a name such as \"tip\"; it names the history columns <target>.<name>.ux, .uy");
      m.prefix = s.dotted(fmt::format("monitor.{}", d.name));
      if (const auto [it, added] = lines.emplace(d.name, d.where.line); !added)
        fail_at(m, "name",
                fmt::format("'{}' names two monitors of {} (the other at line {})", d.name, s.header,
                            it->second),
                "Give each [[target.monitor]] of a target a unique name");
      d.at = vec2(m, "at", std::nullopt, "m", "[0.0, 0.0]");
      monitors.push_back(std::move(d));
    }
    return monitors;
  }

  void read_rigid_body(const Scope& s, TargetDef& t) const {
    t.mount = choice(s, "mount", std::nullopt, {"hinged", "springs", "free"});
    t.shape = choice(s, "shape", t.shape, {"rectangle", "polygon"});
    // Keys that do not apply to the shape or the mount are errors.
    auto not_for = [&](std::initializer_list<std::string_view> keys, const std::string& what,
                       const std::string& fix) {
      for (std::string_view key : keys)
        if (s.get(key)) fail_at(s, key, fmt::format("is not used by {}", what), fix);
    };
    const bool rectangle = t.shape == "rectangle";
    if (rectangle) {
      not_for({"outline"}, "a rigid_body of shape \"rectangle\" (it takes center, size and angle)",
              "Remove it, or set shape = \"polygon\"");
      t.center = vec2(s, "center", std::nullopt, "m", "[0.0, -0.005]");
      t.size = vec2(s, "size", std::nullopt, "m", "[0.3, 0.01]");
      if (!(t.size.x > 0.0 && t.size.y > 0.0))
        fail_at(s, "size", fmt::format("must be positive (length, thickness) in m, not {}", show(*s.get("size"))),
                "Set size = [length, thickness], e.g. size = [0.3, 0.01]");
      t.angle = number(s, "angle", t.angle, Range{}, "rad", "0.0");
    } else {
      not_for({"center", "size", "angle"}, "a rigid_body of shape \"polygon\" (it takes outline)",
              "Remove it, or set shape = \"rectangle\"");
      t.outline = points(s, "outline", 1, "m", "[[0.0, 0.0], [0.3, 0.0], [0.3, -0.01]]");
      if (t.outline.size() < 3)
        fail_at(s, "outline", fmt::format("has {} corners; a polygon needs at least 3", t.outline.size()),
                "Give at least 3 corners, e.g. outline = [[0.0, 0.0], [0.3, 0.0], [0.3, -0.01]]");
    }
    if (s.get("density") && s.get("mass"))
      fail_at(s, "mass", "and density are both given; the mass is density times area",
              "Give one of them: remove mass or density");
    if (s.get("mass"))
      t.mass = number(s, "mass", std::nullopt, kPositive, "kg/m", "8.1");
    else
      t.density = number(s, "density", std::nullopt, kPositive, "kg/m^3", "2700.0");
    if (s.get("inertia")) t.inertia = number(s, "inertia", std::nullopt, kPositive, "kg m^2/m", "0.06");
    t.initial_rotation = number(s, "initial_rotation", t.initial_rotation, Range{}, "rad", "0.0");
    t.initial_angular_velocity =
        number(s, "initial_angular_velocity", t.initial_angular_velocity, Range{}, "rad/s", "0.0");
    const std::string mount = fmt::format("a rigid_body of mount \"{}\"", t.mount);
    if (t.mount == "hinged") {
      not_for({"kx", "ky", "cx", "cy", "lock_x", "lock_y", "lock_rotation", "initial_displacement",
               "initial_velocity"},
              mount + " (it takes hinge, rotational_stiffness, rotational_damping, "
                      "initial_rotation and initial_angular_velocity)",
              "Remove it, or set mount = \"springs\"");
      t.hinge = vec2(s, "hinge", std::nullopt, "m", "[0.0, 0.0]");
    } else {
      not_for({"hinge"}, mount + " (only a hinged body has a hinge)",
              "Remove it, or set mount = \"hinged\"");
      if (t.mount == "free")
        not_for({"rotational_stiffness", "rotational_damping", "kx", "ky", "cx", "cy", "lock_x",
                 "lock_y", "lock_rotation"},
                mount + " (no spring holds it)", "Remove it, or set mount = \"springs\"");
      t.initial_displacement = vec2(s, "initial_displacement", t.initial_displacement, "m", "[0.0, 0.0]");
      t.initial_velocity = vec2(s, "initial_velocity", t.initial_velocity, "m/s", "[0.0, 0.0]");
    }
    if (t.mount == "springs") {
      t.kx = number(s, "kx", t.kx, kNonNegative, "N/m per m", "1.0e5");
      t.ky = number(s, "ky", t.ky, kNonNegative, "N/m per m", "1.0e5");
      t.cx = number(s, "cx", t.cx, kNonNegative, "N s/m per m", "100.0");
      t.cy = number(s, "cy", t.cy, kNonNegative, "N s/m per m", "100.0");
      t.lock_x = boolean(s, "lock_x", t.lock_x);
      t.lock_y = boolean(s, "lock_y", t.lock_y);
      if (s.get("lock_rotation")) t.lock_rotation = boolean(s, "lock_rotation", true);
      const bool rotation_locked = t.lock_rotation.value_or(true);
      if (t.lock_x && t.lock_y && rotation_locked)
        fail_at(s, s.get("lock_rotation") ? "lock_rotation" : "lock_y",
                "locks the last free motion: lock_x, lock_y and lock_rotation (default true) are all "
                "true, so nothing could move",
                "Unlock one of them, e.g. lock_y = false");
      for (auto [lock, k, c] : {std::tuple{t.lock_x, "kx", "cx"}, std::tuple{t.lock_y, "ky", "cy"}})
        for (std::string_view key : {k, c})
          if (lock && s.get(key))
            fail_at(s, key, fmt::format("does not apply: the motion is locked ({} = true)",
                                        key[1] == 'x' ? "lock_x" : "lock_y"),
                    "Remove it, or unlock that motion");
      if (rotation_locked)
        for (std::string_view key : {"rotational_stiffness", "rotational_damping"})
          if (s.get(key))
            fail_at(s, key, "does not apply: the rotation is locked (lock_rotation defaults to true)",
                    "Remove it, or set lock_rotation = false");
    }
    if (t.mount != "free") {
      t.rotational_stiffness =
          number(s, "rotational_stiffness", t.rotational_stiffness, kNonNegative, "N m/rad per m", "1.0e4");
      t.rotational_damping =
          number(s, "rotational_damping", t.rotational_damping, kNonNegative, "N m s/rad per m", "1.0");
    }
  }

  void read_elastic_beam(const Scope& s, TargetDef& t) const {
    t.start = vec2(s, "start", std::nullopt, "m", "[-0.4, 0.0]");
    t.end = vec2(s, "end", std::nullopt, "m", "[0.4, 0.0]");
    if (t.start.x == t.end.x && t.start.y == t.end.y)
      fail_at(s, "end", "is the same point as start", "Give the beam two distinct ends");
    const double length = norm(t.end - t.start);
    t.thickness = number(s, "thickness", std::nullopt, kPositive, "m", "0.00635");
    if (!(t.thickness < length))
      fail_at(s, "thickness",
              fmt::format("must be below the beam's length {} m (start to end), not {}", length, t.thickness),
              "Give the beam's thickness, normal to start -> end, e.g. thickness = 0.00635");
    t.density = number(s, "density", std::nullopt, kPositive, "kg/m^3", "2700.0");
    t.youngs_modulus = number(s, "youngs_modulus", std::nullopt, kPositive, "Pa", "69.0e9");
    t.poisson_ratio =
        number(s, "poisson_ratio", t.poisson_ratio, Range{-1.0, 0.5, true, true}, "", "0.3");
    t.plane_strain = boolean(s, "plane_strain", t.plane_strain);
    t.elements = integer(s, "elements", t.elements, 1, "20");
    t.start_condition = choice(s, "start_condition", t.start_condition, {"clamped", "pinned", "free"});
    t.end_condition = choice(s, "end_condition", t.end_condition, {"clamped", "pinned", "free"});
    if (t.start_condition == "free" && t.end_condition == "free")
      fail_at(s, s.get("end_condition") ? "end_condition" : "start_condition",
              "leaves the beam free at both ends: nothing holds it",
              "Hold one end, e.g. start_condition = \"clamped\"");
    if (t.start_condition == "clamped" && t.end_condition == "clamped" && t.elements < 2)
      fail_at(s, "elements", "must be >= 2 for a beam clamped at both ends (one element has no free dof)",
              "Set e.g. elements = 20");
    t.rayleigh_alpha = number(s, "rayleigh_alpha", t.rayleigh_alpha, kNonNegative, "1/s", "0.0");
    t.rayleigh_beta = number(s, "rayleigh_beta", t.rayleigh_beta, kNonNegative, "s", "0.0");
  }

  /// A trial construction of a moving target: what its own checks reject (an outline that
  /// crosses itself, too many wall nodes) becomes an InputError at the key it names.
  void try_build(const Scope& s, const CaseDef& def, const TargetDef& t) const {
    try {
      build_target(t, def.fluid.spacing, def.fluid.gravity);
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();
      const std::size_t colon = what.find("': ");
      std::string field;
      if (colon != std::string::npos) {
        const std::size_t begin = colon + 3;
        field = what.substr(begin, what.find_first_of(" ,[.", begin) - begin);
      }
      if (field == "monitors") field = "monitor";
      const bool known = has_key(*find_table("target"), field);
      fail(known && s.get(field) ? s.get(field) : s.anchor, known ? s.dotted(field) : s.prefix,
           fmt::format("is not a valid {}: {}", t.type, what),
           fmt::format("Check {} against the {} keys in the README's case-file format",
                       known ? field : "the target", t.type));
    }
  }

  /// The keys of a rigid_leading_edge, then a trial construction: what the target's own
  /// checks reject (no apex, a spacing too small for Box2D) becomes an InputError here.
  void read_leading_edge(const Scope& s, const CaseDef& def, TargetDef& t) const {
    constexpr std::string_view nose_example = "[[-0.040, -0.100], [0.0, 0.100], [0.040, -0.100]]";
    t.degree = integer(s, "degree", t.degree, 1, "2");
    t.nose = points(s, "nose", 1, "m", nose_example);
    if (t.nose.size() < static_cast<std::size_t>(t.degree) + 1)
      fail_at(s, "nose",
              fmt::format("has {} control point{}, too few for a B-spline of degree {}: it needs "
                          "at least degree + 1 = {}",
                          t.nose.size(), t.nose.size() == 1 ? "" : "s", t.degree, t.degree + 1),
              fmt::format("Give at least {} control points, e.g. nose = {} with degree = 2, or "
                          "lower degree",
                          t.degree + 1, nose_example));
    t.straight = points(s, "straight", 0, "m", "[[0.0, -0.300]]");
    try {
      const structure::RigidLeadingEdge edge(leading_edge_def(t, def.fluid.spacing));
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();
      const bool spacing = what.find("': node_spacing") != std::string::npos;
      const bool apex = what.find("no apex") != std::string::npos;
      fail(s.anchor, spacing ? s.dotted("node_spacing") : apex ? s.dotted("nose") : s.prefix,
           fmt::format("is not a valid leading edge: {}", what),
           spacing ? "Increase node_spacing (it defaults to the fluid spacing h)"
           : apex  ? "Give nose control points whose curve has a highest point with a horizontal "
                     "tangent inside it, e.g. nose = [[-0.040, -0.100], [0.0, 0.100], "
                     "[0.040, -0.100]]"
                   : "Check nose, straight and node_spacing: the outline must be a closed "
                     "polygon enclosing an area, its segments longer than node_spacing allows");
    }
  }

  void read_probes(const toml::table& root, CaseDef& def) const {
    for (const Scope& s : elements(root, "probe")) {
      ProbeDef p;
      p.where = where(s.anchor);
      p.name = s.prefix.substr(std::string_view("probe.").size());
      p.type = choice(s, "type", p.type, {"point", "line"});
      p.target = text(s, "target", std::nullopt);
      const bool known = std::any_of(def.targets.begin(), def.targets.end(),
                                     [&](const TargetDef& t) { return t.name == p.target; });
      if (!known) {
        std::vector<std::string> names;
        for (const TargetDef& t : def.targets) names.push_back(t.name);
        fail_at(s, "target",
                fmt::format("names no target: '{}'; the targets are: {}", p.target,
                            names.empty() ? "(none)" : fmt::format("{}", fmt::join(names, ", "))),
                "Set target to the name of a [[target]]");
      }
      const bool point = p.type == "point";
      const std::string_view unused = point ? "times" : "at";
      if (s.get(unused))
        fail_at(s, unused, fmt::format("is not used by a {} probe", p.type),
                "Remove it: a point probe takes `at`, a line probe `times`");
      if (point) {
        p.at = vec2(s, "at", std::nullopt, "m", "[0.0, 0.0]");
      } else {
        const toml::node* n = s.get("times");
        if (n == nullptr) missing(s, "times", "[0.005]");
        const toml::array* a = n->as_array();
        bool ok = a && !a->empty();
        for (std::size_t i = 0; ok && i < a->size(); ++i) {
          const std::optional<double> t = as_double(*a->get(i));
          ok = t && kNonNegative.contains(*t);
          if (ok) p.times.push_back(*t);
        }
        if (!ok)
          fail(n, s.dotted("times"),
               fmt::format("must be a non-empty array of times >= 0 in s, not {}", show(*n)),
               "Write e.g. times = [0.005]");
      }
      def.probes.push_back(std::move(p));
    }
  }

  std::string source_;
};

CaseDef read_case_text(const std::string& text, const std::string& source,
                       const std::string& default_name, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw InputError({source, static_cast<int>(e.source().begin.line)}, "",
                     fmt::format("TOML syntax error: {}", e.description()),
                     "Fix the syntax on this line (TOML: https://toml.io)");
  }
  for (const std::string& o : overrides) apply_override(root, o);
  return Reader(source).read(root, default_name);
}

// ---------------------------------------------------------------------------------------------
// Geometry, for resolve_case.

/// A target's wall as a polyline, m: a plate's two ends, or the wall nodes at rest of any other
/// target (a closed outline), built by the target itself.
struct Outline {
  std::vector<Vec2> points;
  bool closed = false;
  std::size_t segments() const { return closed ? points.size() : points.size() - 1; }
  Vec2 a(std::size_t i) const { return points[i]; }
  Vec2 b(std::size_t i) const { return points[(i + 1) % points.size()]; }
};

/// @pre t was read (and so checked) by the Reader; h is the fluid spacing, m.
Outline outline_of(const TargetDef& t, double h, Vec2 g) {
  if (t.type == "rigid_plate") return {{t.start, t.end}, false};
  const structure::WallGeometry w = build_target(t, h, g)->wall();
  Outline o;
  o.closed = w.closed;
  for (std::size_t i = 0; i < w.x.size(); ++i) o.points.push_back({w.x[i], w.y[i]});
  return o;
}

std::vector<Outline> outlines_of(const CaseDef& def) {
  std::vector<Outline> out;
  for (const TargetDef& t : def.targets) out.push_back(outline_of(t, def.fluid.spacing, def.fluid.gravity));
  return out;
}

/// Whether p lies inside the closed polygon (ray crossing).
bool inside(const Outline& o, Vec2 p) {
  if (!o.closed) return false;
  bool in = false;
  for (std::size_t i = 0; i < o.segments(); ++i) {
    const Vec2 a = o.a(i), b = o.b(i);
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x))
      in = !in;
  }
  return in;
}

/// The distance between a body and a target's outline, m; 0 when they meet or the body lies
/// inside a closed outline.
double body_outline_distance(const BodyDef& b, const Outline& o) {
  if (inside(o, b.shape == "rectangle" ? b.center : b.tip)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0; i < o.segments(); ++i)
    d = std::min(d, body_segment_distance(b, o.a(i), o.b(i)));
  return d;
}

double point_outline_distance(Vec2 p, const Outline& o) {
  double d = kInf;
  for (std::size_t i = 0; i < o.segments(); ++i)
    d = std::min(d, distance_to_segment(p, o.a(i), o.b(i)));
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
    for (const Vec2 p : o.points) grow(p);
  const double margin = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  return {box.lo - Vec2{margin, margin}, box.hi + Vec2{margin, margin}};
}

// ---------------------------------------------------------------------------------------------
// CaseDef -> TOML

/// A double as TOML text that reads back exactly (shortest round-trip form, always a float).
std::string num(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string vec(Vec2 v) {
  return fmt::format("[{}, {}]", num(v.x), num(v.y));
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string num_or_auto(const std::optional<double>& v) {
  return v ? num(*v) : "\"auto\"";
}

}  // namespace

CaseDef read_case_file(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({name, 0}, "",
                     std::filesystem::exists(path, ec) ? "the case file is not a regular file"
                                                       : "no such case file",
                     "Check the path; `gannet run` with no case file runs the default case");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || !text)
    throw InputError({name, 0}, "", "cannot read the case file", "Check its permissions");
  return read_case_text(text.str(), name, path.stem().string(), overrides);
}

CaseDef read_case_string(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides) {
  return read_case_text(text, source, "default", overrides);
}

CaseDef resolve_case(CaseDef def) {
  const SourceLocation file{def.source, 0};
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
    if (p.type != "point") continue;
    const auto t = std::find_if(def.targets.begin(), def.targets.end(),
                                [&](const TargetDef& x) { return x.name == p.target; });
    if (t == def.targets.end())
      throw InputError(p.where, "probe." + p.name + ".target",
                       fmt::format("names no target: '{}'", p.target),
                       "Set target to the name of a [[target]]");
    const double d = point_outline_distance(
        p.at, outlines[static_cast<std::size_t>(t - def.targets.begin())]);
    if (d > 2.0 * def.fluid.spacing)
      throw InputError(p.where, "probe." + p.name + ".at",
                       fmt::format("is {:.4g} m from target '{}', farther than 2 spacings ({} m)",
                                   d, t->name, 2.0 * def.fluid.spacing),
                       "Put the probe on the target's wall");
  }
  for (TargetDef& t : def.targets) {
    if (!t.node_spacing) t.node_spacing = def.fluid.spacing;
    if (t.moves() && !t.gravity) t.gravity = def.fluid.gravity;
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
  return def;
}

std::string to_toml(const CaseDef& def) {
  const fluid::FluidDef& f = def.fluid;
  std::string s = fmt::format("# gannet case {}, every value explicit, read from {}. SI units.\n",
                              quoted(def.name), quoted(def.source));
  auto line = [&](std::string_view key, const std::string& value, std::string_view comment = {}) {
    s += comment.empty() ? fmt::format("{} = {}\n", key, value)
                         : fmt::format("{} = {}  # {}\n", key, value, comment);
  };
  s += "\n[case]\n";
  line("name", quoted(def.name));
  if (!def.description.empty()) line("description", quoted(def.description));
  s += "\n[fluid]\n";
  line("density", num(f.density), "kg/m^3");
  line("viscosity", num(f.viscosity), "Pa s");
  line("gravity", vec(f.gravity), "m/s^2");
  line("spacing", num(f.spacing), "h, m");
  line("alpha", num(f.alpha), "multiple of h");
  line("omega", num(f.omega));
  line("gamma", num(f.gamma), "multiple of h");
  line("contact_distance", num(f.contact_distance), "multiple of h");
  line("mass_correction", num(f.mass_correction), "fraction of the volume error restored per step");
  line("scaling_velocity", def.scaling_velocity_auto ? "\"auto\"" : num(f.scaling_velocity), "m/s");
  line("wall_condition",
       f.wall_condition == fluid::WallCondition::no_slip ? "\"no_slip\"" : "\"free_slip\"");
  s += "\n[solver]\n";
  line("picard_tolerance", num(f.picard_tolerance));
  line("picard_max_iterations", fmt::format("{}", f.picard_max_iterations));
  line("linear_solver", f.linear_solver == fluid::LinearSolverKind::umfpack ? "\"umfpack\"" : "\"fgmres\"");
  s += "\n[time]\n";
  line("dt", num_or_auto(def.time.dt), "s");
  line("end", num_or_auto(def.time.end), "s");
  line("max_retries", fmt::format("{}", def.time.max_retries));
  line("hold_steps", fmt::format("{}", def.time.hold_steps));
  s += "\n[domain]\n";
  line("box",
       def.domain_auto ? "\"auto\"" : fmt::format("[{}, {}]", vec(f.domain.lo), vec(f.domain.hi)),
       "m");
  s += "\n[coupling]\n";
  line("scheme", quoted(def.coupling.scheme));
  line("omega", num(def.coupling.omega), "implicit, iqn_ils: first relaxation");
  line("tolerance", num(def.coupling.tolerance), "implicit, iqn_ils: relative interface residual");
  line("max_iterations", fmt::format("{}", def.coupling.max_iterations), "implicit, iqn_ils");
  line("reuse", fmt::format("{}", def.coupling.reuse), "iqn_ils: past steps reused");
  s += "\n[output]\n";
  line("vtk_interval", num(def.output.vtk_interval), "s");
  line("progress", def.output.progress ? "true" : "false");
  line("render", def.output.render ? "true" : "false");
  line("render_field", quoted(def.output.render_field), "pressure, velocity or fragment");
  line("render_every", fmt::format("{}", def.output.render_every), "every N-th VTK frame");
  for (const BodyDef& b : def.bodies) {
    s += "\n[[body]]\n";
    line("name", quoted(b.name));
    line("shape", quoted(b.shape));
    if (b.shape == "rectangle") {
      line("center", vec(b.center), "m");
      line("size", vec(b.size), "m");
    } else {
      line("tip", vec(b.tip), "m");
      line("radius", num(b.radius), "m");
      line("length", num(b.length), "m");
      line("direction", vec(b.direction));
    }
    line("velocity", vec(b.velocity), "m/s");
  }
  for (const TargetDef& t : def.targets) {
    s += "\n[[target]]\n";
    line("name", quoted(t.name));
    line("type", quoted(t.type));
    auto points = [](const std::vector<Vec2>& ps) {
      std::vector<std::string> v;
      for (const Vec2 p : ps) v.push_back(vec(p));
      return fmt::format("[{}]", fmt::join(v, ", "));
    };
    if (t.type == "rigid_plate") {
      line("start", vec(t.start), "m");
      line("end", vec(t.end), "m");
    } else if (t.type == "rigid_leading_edge") {
      line("nose", points(t.nose), "m, B-spline control points");
      line("degree", fmt::format("{}", t.degree));
      line("straight", points(t.straight), "m, nose end -> these -> nose start");
    } else if (t.type == "rigid_body") {
      line("mount", quoted(t.mount));
      line("shape", quoted(t.shape));
      if (t.shape == "rectangle") {
        line("center", vec(t.center), "m");
        line("size", vec(t.size), "m, length and thickness");
        line("angle", num(t.angle), "rad");
      } else {
        line("outline", points(t.outline), "m");
      }
      if (t.mass)
        line("mass", num(*t.mass), "kg/m");
      else
        line("density", num(t.density.value_or(0.0)), "kg/m^3");
      if (t.inertia) line("inertia", num(*t.inertia), "kg m^2/m, about the centre of mass");
      if (t.mount == "hinged") line("hinge", vec(t.hinge.value_or(Vec2{})), "m");
      if (t.mount == "hinged" || (t.mount == "springs" && !t.lock_rotation.value_or(true))) {
        line("rotational_stiffness", num(t.rotational_stiffness), "N m/rad per m");
        line("rotational_damping", num(t.rotational_damping), "N m s/rad per m");
      }
      if (t.mount == "springs") {
        if (!t.lock_x) line("kx", num(t.kx), "N/m per m");
        if (!t.lock_y) line("ky", num(t.ky), "N/m per m");
        if (!t.lock_x) line("cx", num(t.cx), "N s/m per m");
        if (!t.lock_y) line("cy", num(t.cy), "N s/m per m");
        line("lock_x", t.lock_x ? "true" : "false");
        line("lock_y", t.lock_y ? "true" : "false");
        if (t.lock_rotation) line("lock_rotation", *t.lock_rotation ? "true" : "false");
      }
      line("initial_rotation", num(t.initial_rotation), "rad");
      line("initial_angular_velocity", num(t.initial_angular_velocity), "rad/s");
      if (t.mount != "hinged") {
        line("initial_displacement", vec(t.initial_displacement), "m");
        line("initial_velocity", vec(t.initial_velocity), "m/s");
      }
    } else {
      line("start", vec(t.start), "m");
      line("end", vec(t.end), "m");
      line("thickness", num(t.thickness), "m");
      line("density", num(t.density.value_or(0.0)), "kg/m^3");
      line("youngs_modulus", num(t.youngs_modulus), "Pa");
      line("poisson_ratio", num(t.poisson_ratio));
      line("plane_strain", t.plane_strain ? "true" : "false");
      line("elements", fmt::format("{}", t.elements));
      line("start_condition", quoted(t.start_condition));
      line("end_condition", quoted(t.end_condition));
      line("rayleigh_alpha", num(t.rayleigh_alpha), "1/s");
      line("rayleigh_beta", num(t.rayleigh_beta), "s");
    }
    if (t.gravity) line("gravity", vec(*t.gravity), "m/s^2");
    if (t.node_spacing) line("node_spacing", num(*t.node_spacing), "m");
    for (const MonitorDef& m : t.monitors) {
      s += "\n[[target.monitor]]\n";
      line("name", quoted(m.name));
      line("at", vec(m.at), "m");
    }
  }
  for (const ProbeDef& p : def.probes) {
    s += "\n[[probe]]\n";
    line("name", quoted(p.name));
    line("type", quoted(p.type));
    line("target", quoted(p.target));
    if (p.type == "point") {
      line("at", vec(p.at), "m");
    } else {
      std::vector<std::string> times;
      for (const double t : p.times) times.push_back(num(t));
      line("times", fmt::format("[{}]", fmt::join(times, ", ")), "s");
    }
  }
  return s;
}

}  // namespace gannet::cases
