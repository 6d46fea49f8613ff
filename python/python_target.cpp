#include "python/python_target.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/serial.hpp"

namespace py = pybind11;

namespace gannet::python {

namespace {

/// A NumPy array over v's elements, without a copy, for the length of a call.
py::array_t<double> borrow(const std::vector<double>& v, bool writable) {
  // A base object that owns nothing keeps NumPy from copying the data.
  py::array_t<double> a({static_cast<py::ssize_t>(v.size())}, {py::ssize_t{sizeof(double)}},
                        v.data(), py::capsule(v.data(), [](void*) {}));
  if (!writable)
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

constexpr const char* kMethods[] = {
    "name",       "wall",          "set_loads",   "recover_penetration", "advance",
    "save_state", "restore_state", "write_state", "read_state",          "report"};

}  // namespace

PythonTarget::PythonTarget(py::object target) : target_(std::move(target)) {
  std::string missing;
  for (const char* method : kMethods)
    if (!py::hasattr(target_, method) || !PyCallable_Check(target_.attr(method).ptr()))
      missing += std::string(missing.empty() ? "" : ", ") + method;
  if (!missing.empty())
    throw py::type_error("a target needs the methods of gannet.Target; " +
                         py::repr(target_).cast<std::string>() + " lacks " + missing);
  name_ = target_.attr("name")().cast<std::string>();
  if (name_.empty() || name_.find_first_of(".,\" \n") != std::string::npos)
    throw py::value_error(
        "a target's name() must be non-empty, without '.', ',', '\"' or "
        "spaces, not '" +
        name_ + "'");
}

PythonTarget::~PythonTarget() {
  py::gil_scoped_acquire gil;
  target_ = py::object();
}

structure::WallGeometry PythonTarget::wall() const {
  py::object w = target_.attr("wall")();
  structure::WallGeometry g;
  g.x = w.attr("x").cast<std::vector<double>>(), g.y = w.attr("y").cast<std::vector<double>>();
  g.vx = w.attr("vx").cast<std::vector<double>>(), g.vy = w.attr("vy").cast<std::vector<double>>();
  g.closed = w.attr("closed").cast<bool>();
  const std::size_t n = g.x.size();
  if (n < 2 || g.y.size() != n || g.vx.size() != n || g.vy.size() != n)
    throw py::value_error("target '" + name_ +
                          "': wall() must give x, y, vx and vy of the same length, at least 2");
  return g;
}

void PythonTarget::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  target_.attr("set_loads")(borrow(fx, false), borrow(fy, false));
}

std::size_t PythonTarget::recover_penetration(const std::vector<double>& x0,
                                              const std::vector<double>& y0, std::vector<double>& x,
                                              std::vector<double>& y, double clearance) const {
  return target_
      .attr("recover_penetration")(borrow(x0, false), borrow(y0, false), borrow(x, true),
                                   borrow(y, true), clearance)
      .cast<std::size_t>();
}

void PythonTarget::advance(double dt) {
  target_.attr("advance")(dt);
}
void PythonTarget::save_state() {
  target_.attr("save_state")();
}
void PythonTarget::restore_state() {
  target_.attr("restore_state")();
}

void PythonTarget::write_state(serial::Writer& out) const {
  const std::string bytes = target_.attr("write_state")().cast<py::bytes>();
  out("python_state", bytes);
}

void PythonTarget::read_state(serial::Reader& in) {
  std::string bytes;
  in("python_state", bytes);
  target_.attr("read_state")(py::bytes(bytes));
}

std::vector<structure::Reported> PythonTarget::report() const {
  std::vector<structure::Reported> out;
  for (auto item : target_.attr("report")().cast<py::dict>())
    out.push_back({item.first.cast<std::string>(), item.second.cast<double>()});
  return out;
}

}  // namespace gannet::python
