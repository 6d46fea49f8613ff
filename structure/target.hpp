#pragma once
// The target interface (docs/design.md "The target interface"): a handful of
// methods, none with a silent default. The fluid never sees this: coupling/ turns a target's
// wall into fluid::WallNodes and hands the loads back.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/vec2.hpp"

namespace gannet::serial {
class Writer;
class Reader;
}  // namespace gannet::serial

namespace gannet::structure {

/// A target's wall as the fluid sees it: nodes in order along its surface.
struct WallGeometry {
  std::vector<double> x, y;    ///< node positions at t^{n+1}, m
  std::vector<double> vx, vy;  ///< node velocities at t^{n+1}, m/s
  bool closed = false;         ///< the last node joins the first
};

/// The most wall nodes a target may have: its check() refuses a node_spacing that gives more.
inline constexpr double kMaxWallNodes = 1e6;

/// What is wrong with a target's definition (its *Def struct), as its check() finds it.
struct DefProblem {
  std::string
      field;  ///< the field, named as in the case file ("node_spacing"); empty: the whole target
  std::string
      problem;      ///< what is wrong, phrased to follow the field's name ("must be > 0 m, not -1")
  std::string fix;  ///< how to fix it, one sentence
};

/// A point that a moving target follows: history columns <target>.<name>.ux and .uy.
struct MonitorDef {
  std::string name;  ///< non-empty, without dots, unique within its target
  Vec2 at;  ///< the point at rest, m (a rigid body's attached point; a beam's nearest axis point)
};

/// The first problem of a target's monitors (an empty, dotted or repeated name, a non-finite
/// point), reported as field "monitor", or nullopt.
std::optional<DefProblem> check_monitors(const std::vector<MonitorDef>& monitors);

/// Throws std::invalid_argument "<who>: <field> <problem>" for a constructor given a definition
/// that its check() rejects.
[[noreturn]] void throw_invalid(const std::string& who, const DefProblem& problem);

/// One quantity a target reports for history.csv, e.g. {"fx", N/m}.
struct Reported {
  std::string key;  ///< column suffix: history column <target>.<key>
  double value;     ///< SI value: force N/m, displacement m, angle rad, energy J/m
};

class Target {
 public:
  virtual ~Target() = default;
  /// The target's unique name, from the case file.
  virtual const std::string& name() const = 0;
  /// Its wall nodes, positions and velocities at t^{n+1}; the count never changes.
  virtual WallGeometry wall() const = 0;
  /// The fluid's force on each wall node, in wall() order, N/m.
  virtual void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) = 0;
  /// Penetration recovery: puts fluid points that crossed the wall during the last fluid step
  /// back on the fluid side, `clearance` (m) off the wall. (x0, y0) are the points at t^n and
  /// (x, y) at t^{n+1}, corrected in place; the wall is the one of wall(). Returns how many
  /// points were moved.
  virtual std::size_t recover_penetration(const std::vector<double>& x0,
                                          const std::vector<double>& y0, std::vector<double>& x,
                                          std::vector<double>& y, double clearance) const = 0;
  /// Advances the target from t^n to t^n + dt, s, under the last loads.
  virtual void advance(double dt) = 0;
  /// Saves the state at t^n, for implicit coupling and retries.
  virtual void save_state() = 0;
  /// Restores the last saved state.
  virtual void restore_state() = 0;
  /// Writes its state between two steps (what the next advance() starts from, and what
  /// report() reads) into a run's checkpoint, bit for bit (common/serial.hpp).
  virtual void write_state(serial::Writer& out) const = 0;
  /// Reads what write_state() wrote, into a target built from the same definition, which then
  /// goes on exactly as the one that wrote it. Throws serial::FormatError.
  virtual void read_state(serial::Reader& in) = 0;
  /// What it reports (force, displacement, energy), always the same keys in the same order.
  virtual std::vector<Reported> report() const = 0;
};

}  // namespace gannet::structure
