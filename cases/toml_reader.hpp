#pragma once
// Reading a case file table by table, key by key: each value's type, range and unit checked,
// and every problem an InputError naming the file, the line, the dotted key, what is wrong and
// how to fix it. The TOML library stays behind this header.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/vec2.hpp"

namespace gannet::cases {

/// An accepted interval of numbers, described in messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  /// Whether v is finite and in the interval.
  bool contains(double v) const;
  /// "a positive number", "a number in (0, 1)", ...
  std::string describe() const;
};
inline constexpr Range kAnyNumber{};
inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
inline constexpr Range kUnitOpen{0.0, 1.0, true, true};
inline constexpr Range kUnitClosed{0.0, 1.0, false, false};

/// The tables a case file may hold and their keys: anything else is an error.
struct TableSchema {
  TableSchema(std::string name_, bool is_array_, std::vector<std::string> keys_)
      : name(std::move(name_)), is_array(is_array_), keys(std::move(keys_)) {}
  std::string name;               ///< "fluid", "target"
  bool is_array = false;          ///< [[name]], addressed by --set name.<element name>.<key>
  std::vector<std::string> keys;  ///< every key it may hold
  /// An element's key whose value is one of `choices`, checked before the element's other keys
  /// (a [[target]]'s type: a type gannet lacks is named before the keys only it would take);
  /// empty: none.
  std::string first_key;
  std::vector<std::string_view> choices;
  /// "[fluid]" or "[[target]]".
  std::string header() const;
  bool has_key(std::string_view key) const;
};

/// One table of a case file being read. Cheap to copy; valid while its CaseDocument lives.
class Scope {
 public:
  /// The dotted prefix of its keys, in messages and for --set: "fluid", "target.edge".
  const std::string& prefix() const { return prefix_; }
  /// How messages name it: "[fluid]", "[[target]] 'edge'".
  const std::string& header() const { return header_; }
  /// The `name` of an element of an array of tables ("edge"); empty for a plain table.
  const std::string& name() const { return name_; }
  /// Where the table starts (line 0 when the file has no such table).
  SourceLocation where() const;
  /// Where the key's value was written: its file and line, or the --set that gave it.
  SourceLocation where(std::string_view key) const;
  /// Whether the file holds the table, and whether the table holds the key.
  bool exists() const;
  bool has(std::string_view key) const;
  /// The keys the table holds, in the file's order.
  std::vector<std::string> keys() const;
  /// The key's value as TOML text, for messages ("" when absent).
  std::string show(std::string_view key) const;
  /// "prefix.key".
  std::string dotted(std::string_view key) const;

  // Typed values. `fallback` is the default; std::nullopt makes the key required. `unit` and
  // `example` go into the message of a bad value.
  double number(std::string_view key, std::optional<double> fallback, Range range,
                std::string_view unit, std::string_view example) const;
  /// A number, or "auto" (the default) as std::nullopt.
  std::optional<double> number_or_auto(std::string_view key, Range range, std::string_view unit,
                                       std::string_view example) const;
  int integer(std::string_view key, int fallback, int lo, std::string_view example) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string text(std::string_view key, std::optional<std::string> fallback) const;
  /// One of `allowed`.
  std::string choice(std::string_view key, std::optional<std::string> fallback,
                     const std::vector<std::string_view>& allowed) const;
  Vec2 vec2(std::string_view key, std::optional<Vec2> fallback, std::string_view unit,
            std::string_view example) const;
  /// An array of points [[x, y], ...] of finite numbers; required when min_count > 0 (and then
  /// at least one point), else empty when absent.
  std::vector<Vec2> points(std::string_view key, std::size_t min_count, std::string_view unit,
                           std::string_view example) const;
  /// The value as an array of numbers, or nullopt when it is not one (absent included).
  std::optional<std::vector<double>> try_numbers(std::string_view key) const;
  /// The value as an array of [x, y] pairs of finite numbers, or nullopt when it is not one.
  std::optional<std::vector<Vec2>> try_points(std::string_view key) const;
  /// Whether the value is the string "auto".
  bool is_auto(std::string_view key) const;
  /// The tables of an array of tables inside this one, [[prefix.key]] (a target's
  /// [[target.monitor]]), each with its `name` (required, unique, non-empty, without dots) and
  /// only the keys `allowed`. `what` names them in messages ("monitor").
  std::vector<Scope> tables(std::string_view key, const std::vector<std::string>& allowed,
                            std::string_view what, std::string_view name_use) const;

  /// Throws the InputError "'prefix.key': problem. fix" at the key's value when present, else
  /// at the table.
  [[noreturn]] void fail_at(std::string_view key, std::string problem, std::string fix) const;
  /// Throws the InputError at the table itself, its key the prefix.
  [[noreturn]] void fail(std::string problem, std::string fix) const;
  /// Throws "is required but missing from <header>". `detail` follows the header in brackets.
  [[noreturn]] void missing(std::string_view key, std::string_view example,
                            std::string_view detail = {}) const;

 private:
  friend class CaseDocument;
  struct Nodes;
  std::shared_ptr<const Nodes> nodes_;
  std::string source_, prefix_, header_, name_;
};

/// A parsed case file with its --set overrides applied, read through Scopes.
class CaseDocument {
 public:
  /// Parses `text`; `source` names it in messages. Throws InputError on a syntax error.
  CaseDocument(const std::string& text, std::string source);
  ~CaseDocument();
  CaseDocument(const CaseDocument&) = delete;
  CaseDocument& operator=(const CaseDocument&) = delete;

  /// Applies one --set PATH=VALUE (VALUE in TOML) against the schema. Throws InputError.
  void apply_override(const std::string& text, const std::vector<TableSchema>& schema);
  /// Checks that the file holds only the schema's tables, each of its kind. Throws InputError.
  void check_tables(const std::vector<TableSchema>& schema) const;
  /// The plain table [name], its keys checked against the schema (it may be absent).
  Scope table(const TableSchema& schema) const;
  /// The elements of the array of tables [[name]], each with its `name` (required, unique,
  /// non-empty, without dots) and its keys checked against the schema.
  std::vector<Scope> elements(const TableSchema& schema) const;
  /// The top-level node `name` as a Scope whose failures point at it (for a missing array).
  SourceLocation where(std::string_view name) const;

 private:
  struct Root;
  std::unique_ptr<Root> root_;
  std::string source_;
};

}  // namespace gannet::cases
