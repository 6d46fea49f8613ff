// The Python module gannet._core (python/gannet/__init__.py re-exports it; README, "Python"):
// cases loaded and overridden as --set does, simulations run or stepped, the state as NumPy views,
// targets written in Python, and gannet's errors as Python exceptions with the same message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/default_case.hpp"
#include "cases/runner.hpp"
#include "common/error.hpp"
#include "common/serial.hpp"
#include "common/version.hpp"
#include "python/python_target.hpp"
#include "structure/outline.hpp"

namespace py = pybind11;

namespace {

using namespace gannet;

/// A read-only NumPy array over the elements [b, e) of a vector, without a copy, which keeps
/// `owner` alive. Valid until the vector changes: the state's arrays, until the next step.
template <class T>
py::array_t<T> slice(const std::vector<T>& v, std::size_t b, std::size_t e, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(e - b)}, {static_cast<py::ssize_t>(sizeof(T))},
                   v.data() + b, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class T>
py::array_t<T> view(const std::vector<T>& v, py::handle owner) {
  return slice(v, 0, v.size(), owner);
}

/// A simulation driven from Python: a cases::Run, with the Python targets it was given.
class PySimulation {
 public:
  PySimulation(const cases::CaseDef& def, std::optional<std::filesystem::path> out,
               const std::vector<py::object>& targets, bool progress) {
    cases::Run::Options options;
    if (out) options.out_dir = *out;
    options.keep_history = true;
    options.progress = progress;
    for (const py::object& t : targets)
      options.extra_targets.push_back(std::make_unique<python::PythonTarget>(t));
    run_ = std::make_unique<cases::Run>(def, std::move(options));
  }

  py::dict step() {
    const coupling::StepReport r = run_->step();
    py::dict d;
    d["step"] = r.step, d["time"] = r.time, d["dt"] = r.dt, d["retries"] = r.retries;
    d["picard_iterations"] = r.fluid.picard_iterations;
    d["coupling_iterations"] = r.coupling_iterations;
    d["coupling_residual"] = r.coupling_residual;
    d["penetrations"] = r.penetrations;
    return d;
  }

  /// Steps to the end; Ctrl-C (a pending Python signal) stops between two steps.
  void run() {
    while (run_->ongoing()) {
      run_->step();
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  const cases::Run& run_state() const { return *run_; }

  py::dict history() const {
    const postproc::History& h = run_->history();
    py::dict d;
    for (const std::string& c : h.columns()) {
      const std::vector<double> v = h.column(c);
      d[py::str(c)] = py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
    }
    return d;
  }

 private:
  std::unique_ptr<cases::Run> run_;
};

const fluid::FluidSolver& fluid_of(const PySimulation& s) {
  return s.run_state().simulation().fluid();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "gannet: PFEM simulation of soft-body (bird) impact on structures (README, Python)";
  m.attr("__version__") = version();
  m.attr("commit") = git_commit();

  // gannet's errors, each with the message the command line prints. Exit codes as attributes.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  static py::exception<EnvironmentError> environment_error(m, "EnvironmentError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      // The message names the file, line and key; the key is an attribute as well.
      py::object error = py::reinterpret_borrow<py::object>(input_error.ptr())(e.what());
      error.attr("key") = e.key();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    } catch (const EnvironmentError& e) {
      PyErr_SetString(environment_error.ptr(), e.what());
    }
  });

  py::class_<cases::CaseDef>(m, "Case", "A resolved case, as gannet run would run it")
      .def_readonly("name", &cases::CaseDef::name)
      .def(
          "to_toml", [](const cases::CaseDef& d) { return cases::to_toml(d); },
          "The case as case.resolved.toml holds it");

  m.def(
      "_load_case",
      [](std::optional<std::filesystem::path> path, const std::vector<std::string>& overrides) {
        cases::CaseDef def = path ? cases::read_case_file(*path, overrides)
                                  : cases::read_case_string(cases::kDefaultCaseText,
                                                            cases::kDefaultCaseName, overrides);
        return cases::resolve_case(std::move(def));
      },
      py::arg("path"), py::arg("overrides"));

  py::class_<structure::WallGeometry>(m, "Wall",
                                      "A target's wall: nodes along its surface (m, m/s)")
      .def(py::init([](std::vector<double> x, std::vector<double> y, std::vector<double> vx,
                       std::vector<double> vy, bool closed) {
             return structure::WallGeometry{std::move(x), std::move(y), std::move(vx),
                                            std::move(vy), closed};
           }),
           py::arg("x"), py::arg("y"), py::arg("vx"), py::arg("vy"), py::arg("closed") = false)
      .def_readonly("x", &structure::WallGeometry::x)
      .def_readonly("y", &structure::WallGeometry::y)
      .def_readonly("vx", &structure::WallGeometry::vx)
      .def_readonly("vy", &structure::WallGeometry::vy)
      .def_readonly("closed", &structure::WallGeometry::closed);

  py::class_<structure::Outline>(m, "Outline",
                                 "A polyline: open (a plate) or closed and clockwise (a solid)")
      .def(py::init<const std::vector<double>&, const std::vector<double>&, bool>(), py::arg("x"),
           py::arg("y"), py::arg("closed"))
      .def("contains",
           [](const structure::Outline& o, double x, double y) {
             return o.contains({x, y});
           })
      .def("distance",
           [](const structure::Outline& o, double x, double y) {
             return o.distance({x, y});
           })
      .def(
          "push_out_inside",
          [](const structure::Outline& o, py::array_t<double> x, py::array_t<double> y,
             double clearance) {
            // In place, on the arrays given (the recover_penetration arguments).
            auto X = x.mutable_unchecked<1>();
            auto Y = y.mutable_unchecked<1>();
            std::vector<double> vx(X.shape(0)), vy(Y.shape(0));
            for (py::ssize_t i = 0; i < X.shape(0); ++i) vx[i] = X(i), vy[i] = Y(i);
            const std::size_t moved = o.push_out_inside(vx, vy, clearance);
            for (py::ssize_t i = 0; i < X.shape(0); ++i) X(i) = vx[i], Y(i) = vy[i];
            return moved;
          },
          py::arg("x"), py::arg("y"), py::arg("clearance"),
          "Puts the points inside the closed outline `clearance` (m) outside it, in place; "
          "returns how many moved");

  py::class_<PySimulation>(m, "_Simulation")
      .def(py::init<const cases::CaseDef&, std::optional<std::filesystem::path>,
                    const std::vector<py::object>&, bool>(),
           py::arg("case"), py::arg("out"), py::arg("targets"), py::arg("progress"))
      .def("step", &PySimulation::step)
      .def("run", &PySimulation::run)
      .def_property_readonly(
          "time", [](const PySimulation& s) { return s.run_state().simulation().time(); })
      .def_property_readonly(
          "steps", [](const PySimulation& s) { return s.run_state().simulation().steps(); })
      .def_property_readonly("ongoing",
                             [](const PySimulation& s) { return s.run_state().ongoing(); })
      .def_property_readonly("case", [](const PySimulation& s) { return s.run_state().def(); })
      .def("_history", &PySimulation::history)
      .def("_particles",
           [](py::object self) {
             const fluid::Particles& P = fluid_of(self.cast<const PySimulation&>()).particles();
             py::dict d;
             d["x"] = view(P.x, self), d["y"] = view(P.y, self);
             d["vx"] = view(P.vx, self), d["vy"] = view(P.vy, self);
             d["p"] = view(P.p, self), d["id"] = view(P.id, self);
             d["mass"] = view(P.mass, self);
             return d;
           })
      .def("_triangles",
           [](py::object self) {
             const fluid::Mesh& mesh = fluid_of(self.cast<const PySimulation&>()).mesh();
             py::array_t<int> a({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t{3}},
                                {static_cast<py::ssize_t>(sizeof(std::array<int, 3>)),
                                 static_cast<py::ssize_t>(sizeof(int))},
                                mesh.triangles.empty() ? nullptr : mesh.triangles.front().data(),
                                self);
             py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
             return a;
           })
      .def("_targets", [](py::object self) {
        const PySimulation& s = self.cast<const PySimulation&>();
        const coupling::Simulation& sim = s.run_state().simulation();
        const fluid::FluidSolver& fluid = sim.fluid();
        py::list out;
        for (std::size_t k = 0; k < sim.targets().size(); ++k) {
          const structure::Target& t = *sim.targets()[k];
          const std::size_t b = sim.wall_offset(k), e = sim.wall_offset(k + 1);
          py::dict d;
          d["name"] = t.name();
          d["x"] = slice(fluid.walls().x, b, e, self), d["y"] = slice(fluid.walls().y, b, e, self);
          d["vx"] = slice(fluid.walls().vx, b, e, self);
          d["vy"] = slice(fluid.walls().vy, b, e, self);
          d["fx"] = slice(fluid.wall_loads().fx, b, e, self);
          d["fy"] = slice(fluid.wall_loads().fy, b, e, self);
          d["p"] = slice(fluid.wall_loads().p, b, e, self);
          py::dict report;
          for (const auto& r : t.report()) report[py::str(r.key)] = r.value;
          d["report"] = report;
          out.append(d);
        }
        return out;
      });
}
