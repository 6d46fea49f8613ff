#pragma once
// The target types of the case format. A type is registered once, in one file of cases/targets/
// (or from outside gannet, before a case is read): its name, its keys, how to read them from its
// [[target]] table and write them back, how to check and build it. The reader, the writer, the
// scenario builder and the geometry checks all go through the registry; nothing central grows a
// branch per type (README "How to add a target").

#include <any>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cases/toml_reader.hpp"
#include "cases/toml_writer.hpp"
#include "common/vec2.hpp"
#include "structure/outline.hpp"
#include "structure/target.hpp"

namespace gannet::cases {

/// The fluid's values that a target's defaults come from; the fluid is read first.
struct TargetContext {
  double spacing = 0.0;  ///< the fluid's h, m: the default wall-node spacing
  Vec2 gravity{0.0,
               0.0};  ///< the fluid's gravity, m/s^2: the default body force on a target that moves
};

/// A target type. `Def` is the structure's own definition struct (structure::RigidPlateDef, ...),
/// defaults in the struct; the case file's [[target]] table holds its fields as keys.
template <class Def>
struct TargetType {
  std::string name;  ///< the `type` of its [[target]] tables, e.g. "rigid_plate"
  std::vector<std::string>
      keys;            ///< the keys it takes besides name and type, in the order messages list them
  bool moves = false;  ///< it moves, so it needs a two-way coupling scheme
  /// Reads its keys, each type- and range-checked by the Scope, into a Def (the `name` is
  /// s.name()); throws InputError through the Scope for what it rejects.
  std::function<Def(const Scope& s, const TargetContext& context)> read;
  /// Writes every field back, so that the text reads back into the same Def.
  std::function<void(const Def& def, TomlWriter& w)> write;
  /// The structure's own check of a Def: the first problem, naming its field, or nullopt.
  std::function<std::optional<structure::DefProblem>(const Def& def)> check;
  /// Builds the target. @pre check(def) found nothing.
  std::function<std::unique_ptr<structure::Target>(const Def& def)> build;
  /// Its wall at rest for the case's geometry checks (gaps, probes, the "auto" domain and end
  /// time); left empty, the wall() of the built target.
  std::function<structure::Outline(const Def& def)> outline;
  /// The memory it needs besides its wall nodes, bytes, for the run's size check (a beam's IDA);
  /// left empty, none.
  std::function<double(const Def& def)> memory;
  /// Its monitors ([[target.monitor]]), for the case's check that each lies on the target; left
  /// empty, it has none.
  std::function<std::vector<structure::MonitorDef>(const Def& def)> monitors;
};

/// A registered type, its Def behind std::any (TargetDef::def).
struct RegisteredTarget {
  std::string name;
  std::vector<std::string> keys;
  bool moves = false;
  std::function<std::any(const Scope&, const TargetContext&)> read;
  std::function<void(const std::any&, TomlWriter&)> write;
  std::function<std::optional<structure::DefProblem>(const std::any&)> check;
  std::function<std::unique_ptr<structure::Target>(const std::any&)> build;
  std::function<structure::Outline(const std::any&)> outline;
  std::function<double(const std::any&)> memory;
  std::function<std::vector<structure::MonitorDef>(const std::any&)> monitors;
};

/// Adds a type. Throws std::logic_error when its name is taken or a function is missing.
void add_target_type(RegisteredTarget type);

/// Registers a target type with the case format.
template <class Def>
void register_target(TargetType<Def> type) {
  if (!type.read || !type.write || !type.check || !type.build)
    throw std::logic_error("register_target '" + type.name +
                           "': read, write, check and build are all needed");
  RegisteredTarget r;
  r.name = std::move(type.name);
  r.keys = std::move(type.keys);
  r.moves = type.moves;
  r.read = [read = std::move(type.read)](const Scope& s, const TargetContext& c) {
    return std::any(read(s, c));
  };
  r.write = [write = std::move(type.write)](const std::any& d, TomlWriter& w) {
    write(std::any_cast<const Def&>(d), w);
  };
  r.check = [check = std::move(type.check)](const std::any& d) {
    return check(std::any_cast<const Def&>(d));
  };
  r.build = [build = std::move(type.build)](const std::any& d) {
    return build(std::any_cast<const Def&>(d));
  };
  if (type.outline)
    r.outline = [outline = std::move(type.outline)](const std::any& d) {
      return outline(std::any_cast<const Def&>(d));
    };
  if (type.memory)
    r.memory = [memory = std::move(type.memory)](const std::any& d) {
      return memory(std::any_cast<const Def&>(d));
    };
  if (type.monitors)
    r.monitors = [monitors = std::move(type.monitors)](const std::any& d) {
      return monitors(std::any_cast<const Def&>(d));
    };
  add_target_type(std::move(r));
}

/// A TargetType named `name` with its keys, whose check is the structure's check(const Def&)
/// and whose build constructs a T from the Def; read and write are left to the caller.
template <class T, class Def>
TargetType<Def> target_type(std::string name, std::vector<std::string> keys, bool moves = false) {
  TargetType<Def> t;
  t.name = std::move(name);
  t.keys = std::move(keys);
  t.moves = moves;
  t.check = [](const Def& d) {
    return check(d);
  };  // the structure's, found by argument-dependent lookup
  t.build = [](const Def& d) { return std::make_unique<T>(d); };
  return t;
}

/// The key node_spacing (m), by default the fluid's spacing h.
double read_node_spacing(const Scope& s, const TargetContext& context);
/// The key gravity (m/s^2) of a target that moves, by default the fluid's gravity.
Vec2 read_gravity(const Scope& s, const TargetContext& context);

/// Every registered type: gannet's own (cases/targets/*.cpp, in file-name order), then those
/// registered from outside, in order.
const std::vector<RegisteredTarget>& target_types();
/// The type of that name, or nullptr.
const RegisteredTarget* find_target_type(std::string_view name);

/// [[target.monitor]]: the points a moving target follows, each with name and at.
std::vector<structure::MonitorDef> read_monitors(const Scope& s);
/// Writes them back, each in its own [[target.monitor]] table.
void write_monitors(const std::vector<structure::MonitorDef>& monitors, TomlWriter& w);

}  // namespace gannet::cases
