#pragma once
// A target written in Python (README, "Python"): an object with the methods of
// structure::Target, which this adapter calls. The module gannet.Target documents them.

#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <vector>

#include "structure/target.hpp"

namespace gannet::python {

class PythonTarget : public structure::Target {
 public:
  /// Throws pybind11::type_error naming the methods `target` lacks.
  explicit PythonTarget(pybind11::object target);
  ~PythonTarget() override;

  const std::string& name() const override { return name_; }
  structure::WallGeometry wall() const override;
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;
  void advance(double dt) override;
  void save_state() override;
  void restore_state() override;
  /// The bytes that the object's write_state() returns.
  void write_state(serial::Writer& out) const override;
  /// Hands the object's read_state() the bytes its write_state() returned.
  void read_state(serial::Reader& in) override;
  /// The object's report(): a dict of key to value (SI), always the same keys in order.
  std::vector<structure::Reported> report() const override;

 private:
  pybind11::object target_;
  std::string name_;
};

}  // namespace gannet::python
