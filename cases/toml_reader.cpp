#include "cases/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <map>
#include <sstream>

#include <toml++/toml.h>

namespace gannet::cases {
namespace {

/// "a" or "b"; "a", "b" or "c": the allowed words of a choice, quoted, for messages.
std::string quoted_list(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k)
    out += fmt::format("{}\"{}\"", k == 0 ? "" : k + 1 == words.size() ? " or " : ", ", words[k]);
  return out;
}

/// A node as TOML text, for messages.
std::string show_node(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

std::optional<double> as_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

std::optional<Vec2> as_point(const toml::node* n) {
  const toml::array* xy = n ? n->as_array() : nullptr;
  if (!xy || xy->size() != 2) return std::nullopt;
  const std::optional<double> x = as_double(*xy->get(0)), y = as_double(*xy->get(1));
  if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) return std::nullopt;
  return Vec2{*x, *y};
}

std::string_view element_name(const toml::node& element) {
  const toml::table* t = element.as_table();
  const toml::node* name = t ? t->get("name") : nullptr;
  const auto* s = name ? name->as_string() : nullptr;
  return s ? std::string_view(s->get()) : std::string_view();
}

/// Whether `name` can name history columns, VTK arrays and files: 1 to 64 letters, digits, '_'
/// or '-' (no dot, which --set and the columns use as a separator; no comma, quote, space,
/// slash or line break).
bool is_plain_name(std::string_view name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

/// A name for a message: quoted, its control characters escaped.
std::string shown_name(std::string_view name) {
  std::string out = "'";
  for (const char c : name)
    out += static_cast<unsigned char>(c) < 0x20
               ? fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)))
               : std::string(1, c);
  return out + "'";
}

constexpr const char* kNameRule =
    "must be 1 to 64 letters, digits, '_' or '-' (it names history columns and files), not {}";

std::string in_unit(std::string_view unit) {
  return unit.empty() ? "" : fmt::format(" in {}", unit);
}

/// Where a node was written: its file and line, or the --set that gave it.
SourceLocation location(const std::string& source, const toml::node* n) {
  if (n == nullptr) return {source, 0};
  const toml::source_region& src = n->source();
  if (src.path && src.path->rfind("--set ", 0) == 0) return {*src.path, 0};
  return {source, static_cast<int>(src.begin.line)};
}

[[noreturn]] void fail_node(const std::string& source, const toml::node* n, const std::string& key,
                            std::string problem, std::string fix) {
  throw InputError(location(source, n), key, std::move(problem), std::move(fix));
}

std::string table_names(const std::vector<TableSchema>& schema) {
  std::vector<std::string> names;
  for (const TableSchema& t : schema) names.push_back(t.header());
  return fmt::format("{}", fmt::join(names, ", "));
}

const TableSchema* find_table(const std::vector<TableSchema>& schema, std::string_view name) {
  for (const TableSchema& t : schema)
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace

bool Range::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::describe() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (lo == 0.0 && hi == inf) return lo_open ? "a positive number" : "a number >= 0";
  if (lo == -inf && hi == inf) return "a number";
  return fmt::format("a number in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

std::string TableSchema::header() const {
  return is_array ? fmt::format("[[{}]]", name) : fmt::format("[{}]", name);
}

bool TableSchema::has_key(std::string_view key) const {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// ---------------------------------------------------------------------------------------------
// Scope

struct Scope::Nodes {
  const toml::table* table = nullptr;  // nullptr when the file has no such table
  const toml::node* anchor = nullptr;  // where to point when a key is missing
  const toml::node* get(std::string_view key) const { return table ? table->get(key) : nullptr; }
};

SourceLocation Scope::where() const {
  return location(source_, nodes_->anchor);
}

SourceLocation Scope::where(std::string_view key) const {
  const toml::node* n = nodes_->get(key);
  return location(source_, n ? n : nodes_->anchor);
}

bool Scope::exists() const {
  return nodes_->table != nullptr;
}

bool Scope::has(std::string_view key) const {
  return nodes_->get(key) != nullptr;
}

std::vector<std::string> Scope::keys() const {
  std::vector<std::string> out;
  if (nodes_->table)
    for (auto&& [key, node] : *nodes_->table) out.emplace_back(key.str());
  return out;
}

std::string Scope::show(std::string_view key) const {
  const toml::node* n = nodes_->get(key);
  return n ? show_node(*n) : std::string();
}

std::string Scope::dotted(std::string_view key) const {
  return fmt::format("{}.{}", prefix_, key);
}

void Scope::fail_at(std::string_view key, std::string problem, std::string fix) const {
  const toml::node* n = nodes_->get(key);
  fail_node(source_, n ? n : nodes_->anchor, dotted(key), std::move(problem), std::move(fix));
}

void Scope::fail(std::string problem, std::string fix) const {
  fail_node(source_, nodes_->anchor, prefix_, std::move(problem), std::move(fix));
}

void Scope::missing(std::string_view key, std::string_view example, std::string_view detail) const {
  fail_node(source_, nodes_->anchor, dotted(key),
            detail.empty() ? fmt::format("is required but missing from {}", header_)
                           : fmt::format("is required but missing from {} ({})", header_, detail),
            fmt::format("Add {} = {} to {}", key, example, header_));
}

double Scope::number(std::string_view key, std::optional<double> fallback, Range r,
                     std::string_view unit, std::string_view example) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    missing(key, example);
  }
  const std::optional<double> v = as_double(*n);
  if (!v || !r.contains(*v))
    fail_node(source_, n, dotted(key),
              fmt::format("must be {}{}, not {}", r.describe(), in_unit(unit), show_node(*n)),
              fmt::format("Set {} to {}, e.g. {} = {}", key, r.describe(), key, example));
  return *v;
}

std::optional<double> Scope::number_or_auto(std::string_view key, Range r, std::string_view unit,
                                            std::string_view example) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr || n->value<std::string_view>() == "auto") return std::nullopt;
  const std::optional<double> v = as_double(*n);
  if (!v || !r.contains(*v))
    fail_node(
        source_, n, dotted(key),
        fmt::format("must be {}{} or \"auto\", not {}", r.describe(), in_unit(unit), show_node(*n)),
        fmt::format("Set {} to {}, e.g. {} = {}, or to \"auto\"", key, r.describe(), key, example));
  return v;
}

int Scope::integer(std::string_view key, int fallback, int lo, std::string_view example) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr || i->get() < lo || i->get() > INT_MAX)
    fail_node(source_, n, dotted(key),
              fmt::format("must be an integer >= {}, not {}", lo, show_node(*n)),
              fmt::format("Set e.g. {} = {}", key, example));
  return static_cast<int>(i->get());
}

bool Scope::boolean(std::string_view key, bool fallback) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) return fallback;
  if (!n->is_boolean())
    fail_node(source_, n, dotted(key), fmt::format("must be true or false, not {}", show_node(*n)),
              fmt::format("Set {} = true or {} = false", key, key));
  return n->as_boolean()->get();
}

std::string Scope::text(std::string_view key, std::optional<std::string> fallback) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    missing(key, "\"...\"");
  }
  if (!n->is_string())
    fail_node(source_, n, dotted(key), fmt::format("must be a string, not {}", show_node(*n)),
              fmt::format("Quote it: {} = \"...\"", key));
  return n->as_string()->get();
}

std::string Scope::choice(std::string_view key, std::optional<std::string> fallback,
                          const std::vector<std::string_view>& allowed) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    missing(key, fmt::format("\"{}\"", allowed.front()));
  }
  const std::optional<std::string_view> v = n->value<std::string_view>();
  if (!v || std::find(allowed.begin(), allowed.end(), *v) == allowed.end())
    fail_node(source_, n, dotted(key),
              fmt::format("must be {}, not {}", quoted_list(allowed), show_node(*n)),
              fmt::format("Set e.g. {} = \"{}\"", key, allowed.front()));
  return std::string(*v);
}

Vec2 Scope::vec2(std::string_view key, std::optional<Vec2> fallback, std::string_view unit,
                 std::string_view example) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    missing(key, example);
  }
  const std::optional<Vec2> v = as_point(n);
  if (!v)
    fail_node(source_, n, dotted(key),
              fmt::format("must be an array of 2 numbers{}, not {}", in_unit(unit), show_node(*n)),
              fmt::format("Write it as {} = {}", key, example));
  return *v;
}

std::vector<Vec2> Scope::points(std::string_view key, std::size_t min_count, std::string_view unit,
                                std::string_view example) const {
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) {
    if (min_count == 0) return {};
    missing(key, example);
  }
  const toml::array* a = n->as_array();
  if (a == nullptr)
    fail_node(
        source_, n, dotted(key),
        fmt::format("must be an array of points [x, y]{}, not {}", in_unit(unit), show_node(*n)),
        fmt::format("Write it as {} = {}", key, example));
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::optional<Vec2> p = as_point(&e);
    if (!p)
      fail_node(source_, &e, dotted(key),
                fmt::format("point {} must be an array of 2 numbers{}, not {}", i + 1,
                            in_unit(unit), show_node(e)),
                fmt::format("Write each point as [x, y], e.g. {} = {}", key, example));
    out.push_back(*p);
  }
  return out;
}

namespace {
/// Each element of the array node n converted by `convert`, or nullopt when n is not an array
/// or an element does not convert.
template <class T, class Convert>
std::optional<std::vector<T>> array_of(const toml::node* n, Convert convert) {
  const toml::array* a = n ? n->as_array() : nullptr;
  if (a == nullptr) return std::nullopt;
  std::vector<T> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::optional<T> v = convert(a->get(i));
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}
}  // namespace

std::optional<std::vector<double>> Scope::try_numbers(std::string_view key) const {
  return array_of<double>(nodes_->get(key), [](const toml::node* e) { return as_double(*e); });
}

std::optional<std::vector<Vec2>> Scope::try_points(std::string_view key) const {
  return array_of<Vec2>(nodes_->get(key), as_point);
}

bool Scope::is_auto(std::string_view key) const {
  const toml::node* n = nodes_->get(key);
  return n != nullptr && n->value<std::string_view>() == "auto";
}

std::vector<Scope> Scope::tables(std::string_view key, const std::vector<std::string>& allowed,
                                 std::string_view what, std::string_view name_use) const {
  std::vector<Scope> out;
  const toml::node* n = nodes_->get(key);
  if (n == nullptr) return out;
  const std::string parent = prefix_.substr(0, prefix_.find('.'));
  const std::string header = fmt::format("[[{}.{}]]", parent, key);
  if (!n->is_array_of_tables())
    fail_node(source_, n, dotted(key),
              fmt::format("must be an array of tables {}, not {}", header, show_node(*n)),
              fmt::format("Write each {} in its own {} section after its [[{}]], with {}", what,
                          header, parent, fmt::join(allowed, " and ")));
  std::map<std::string, int> lines;
  const toml::array& array = *n->as_array();
  for (std::size_t i = 0; i < array.size(); ++i) {
    const toml::node& element = *array.get(i);
    Scope s;
    s.nodes_ = std::make_shared<const Nodes>(Nodes{element.as_table(), &element});
    s.source_ = source_;
    s.prefix_ = dotted(fmt::format("{}[{}]", key, i));
    s.header_ =
        fmt::format("the {} of {} at line {}", header, header_, location(source_, &element).line);
    for (auto&& [k, node] : *element.as_table())
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail_node(source_, &node, s.dotted(k.str()),
                  fmt::format("unknown key '{}'; the keys of {} are: {}", k.str(), header,
                              fmt::join(allowed, ", ")),
                  "Remove it or fix its spelling");
    s.name_ = s.text("name", std::nullopt);
    if (!is_plain_name(s.name_))
      s.fail_at("name", fmt::format(kNameRule, shown_name(s.name_)), std::string(name_use));
    s.prefix_ = dotted(fmt::format("{}.{}", key, s.name_));
    const int line = location(source_, &element).line;
    if (const auto [it, added] = lines.emplace(s.name_, line); !added)
      s.fail_at("name",
                fmt::format("'{}' names two {}s of {} (the other at line {})", s.name_, what,
                            header_, it->second),
                fmt::format("Give each {} of a {} a unique name", header, parent));
    out.push_back(std::move(s));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// CaseDocument

struct CaseDocument::Root {
  toml::table table;
};

CaseDocument::CaseDocument(const std::string& text, std::string source)
    : root_(std::make_unique<Root>()), source_(std::move(source)) {
  try {
    root_->table = toml::parse(std::string_view(text), std::string_view(source_));
  } catch (const toml::parse_error& e) {
    throw InputError({source_, static_cast<int>(e.source().begin.line)}, "",
                     fmt::format("TOML syntax error: {}", e.description()),
                     "Fix the syntax on this line (TOML: https://toml.io)");
  }
}

CaseDocument::~CaseDocument() = default;

void CaseDocument::apply_override(const std::string& text, const std::vector<TableSchema>& schema) {
  toml::table& root = root_->table;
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
  const TableSchema* table = find_table(schema, parts[0]);
  if (table == nullptr)
    throw InputError(
        where, path,
        fmt::format("no such table [{}]; the tables are: {}", parts[0], table_names(schema)),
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
  if (!table->has_key(key))
    throw InputError(where, path,
                     fmt::format("no such key '{}'; the keys of {} are: {}", key, table->header(),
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
                      table->header(),
                      names.empty() ? "(none)" : fmt::format("{}", fmt::join(names, ", "))),
          fmt::format("Use the name of an existing {}", table->header()));
  }
  // Moving the node keeps its source, "--set ...", which locates any later error in it.
  parsed.get("v")->visit([&](auto&& v) { target->insert_or_assign(key, std::move(v)); });
}

void CaseDocument::check_tables(const std::vector<TableSchema>& schema) const {
  for (auto&& [key, node] : root_->table) {
    const TableSchema* t = find_table(schema, key.str());
    if (t == nullptr)
      fail_node(source_, &node, std::string(key.str()),
                fmt::format("{}; the tables are: {}",
                            node.is_table() ? fmt::format("unknown table [{}]", key.str())
                                            : fmt::format("unknown top-level key '{}'", key.str()),
                            table_names(schema)),
                "Remove it or fix its spelling");
    if (t->is_array && !node.is_array_of_tables())
      fail_node(source_, &node, std::string(key.str()),
                fmt::format("must be an array of tables [[{}]]", key.str()),
                fmt::format("Write each {} in its own [[{}]] section", key.str(), key.str()));
    if (!t->is_array && !node.is_table())
      fail_node(source_, &node, std::string(key.str()),
                fmt::format("must be a table [{}], not {}", key.str(), show_node(node)),
                fmt::format("Write it as a [{}] section", key.str()));
  }
}

namespace {
void check_keys(const std::string& source, const toml::table& table, const std::string& prefix,
                const TableSchema& t) {
  for (auto&& [key, node] : table)
    if (!t.has_key(key.str()))
      fail_node(source, &node, fmt::format("{}.{}", prefix, key.str()),
                fmt::format("unknown key '{}'; the keys of {} are: {}", key.str(), t.header(),
                            fmt::join(t.keys, ", ")),
                "Remove it or fix its spelling");
}
}  // namespace

Scope CaseDocument::table(const TableSchema& schema) const {
  Scope s;
  s.nodes_ = std::make_shared<const Scope::Nodes>(
      Scope::Nodes{root_->table.get_as<toml::table>(schema.name), root_->table.get(schema.name)});
  s.source_ = source_;
  s.prefix_ = schema.name;
  s.header_ = schema.header();
  if (s.nodes_->table) check_keys(source_, *s.nodes_->table, s.prefix_, schema);
  return s;
}

std::vector<Scope> CaseDocument::elements(const TableSchema& schema) const {
  std::vector<Scope> scopes;
  const auto* array = root_->table.get_as<toml::array>(schema.name);
  if (array == nullptr) return scopes;
  std::map<std::string, int> lines;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    Scope s;
    s.nodes_ = std::make_shared<const Scope::Nodes>(Scope::Nodes{element.as_table(), &element});
    s.source_ = source_;
    s.prefix_ = fmt::format("{}[{}]", schema.name, i);
    const int line = location(source_, &element).line;
    s.header_ = fmt::format("the [[{}]] at line {}", schema.name, line);
    s.name_ = s.text("name", std::nullopt);
    if (!is_plain_name(s.name_))
      s.fail_at("name", fmt::format(kNameRule, shown_name(s.name_)),
                fmt::format("Give a name such as \"a\"; it is addressed by --set {}.<name>.<key>",
                            schema.name));
    s.prefix_ = fmt::format("{}.{}", schema.name, s.name_);
    if (const auto [it, added] = lines.emplace(s.name_, line); !added)
      s.fail_at("name",
                fmt::format("'{}' names two [[{}]] (the other at line {})", s.name_, schema.name,
                            it->second),
                fmt::format("Give each [[{}]] a unique name", schema.name));
    s.header_ = fmt::format("[[{}]] '{}'", schema.name, s.name_);
    if (!schema.first_key.empty()) s.choice(schema.first_key, std::nullopt, schema.choices);
    check_keys(source_, *s.nodes_->table, s.prefix_, schema);
    scopes.push_back(std::move(s));
  }
  return scopes;
}

SourceLocation CaseDocument::where(std::string_view name) const {
  return location(source_, root_->table.get(name));
}

}  // namespace gannet::cases
