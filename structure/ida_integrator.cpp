#include "structure/ida_integrator.hpp"

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/error.hpp"

namespace gannet::structure {
namespace {

// IDA's and IDALS's flag names are malloc'd by SUNDIALS (measured: both call malloc); freed here.
std::string flag_name(long flag, bool linear_solver) {
  char* name = linear_solver ? IDAGetLinReturnFlagName(flag) : IDAGetReturnFlagName(flag);
  if (name == nullptr) return "unknown";
  std::string text(name);
  std::free(name);
  return text;
}

}  // namespace

struct IdaIntegrator::Impl {
  std::size_t n = 0;
  Residual residual;
  Jacobian jacobian;
  SUNContext context = nullptr;
  N_Vector y = nullptr, yp = nullptr, atol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* ida = nullptr;
  double t = 0.0;  // s
  std::vector<double> y_copy, yp_copy;
  IdaStats earlier;            // counters of the integrations before the last IDAReInit
  std::string ida_message;     // IDA's own text of its last error
  std::string callback_error;  // what a throwing residual or Jacobian said

  ~Impl() {
    if (ida != nullptr) IDAFree(&ida);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (atol != nullptr) N_VDestroy(atol);
    if (yp != nullptr) N_VDestroy(yp);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // Throws NumericalError "<call> failed with flag <f> (<NAME>)[ at t = ... s]: <IDA's message>".
  void check(int flag, const char* call, bool linear_solver = false,
             const double* at_time = nullptr) {
    if (flag >= 0) return;
    std::string message =
        fmt::format("{} failed with flag {} ({})", call, flag, flag_name(flag, linear_solver));
    if (at_time != nullptr) message += fmt::format(" at t = {:.9g} s", *at_time);
    if (!ida_message.empty()) message += ": " + ida_message;
    if (!callback_error.empty()) message += " (" + callback_error + ")";
    ida_message.clear();
    callback_error.clear();
    throw NumericalError(message);
  }
  void require(const void* created, const char* call) {
    if (created == nullptr) throw NumericalError(fmt::format("{} failed: it returned NULL", call));
  }
  void copy_in(N_Vector v, const std::vector<double>& values) {
    std::copy(values.begin(), values.end(), N_VGetArrayPointer(v));
  }
  void copy_out() {
    const double* a = N_VGetArrayPointer(y);
    const double* b = N_VGetArrayPointer(yp);
    y_copy.assign(a, a + n);
    yp_copy.assign(b, b + n);
  }
  IdaStats current() const;

  // IDA's callbacks: user data is this Impl. They never let an exception into SUNDIALS' C code.
  static int residual_trampoline(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* data);
  static int jacobian_trampoline(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r,
                                 SUNMatrix jac, void* data, N_Vector, N_Vector, N_Vector);
  static void error_handler(int code, const char* module, const char* function, char* message,
                            void* data);
};

int IdaIntegrator::Impl::residual_trampoline(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r,
                                             void* data) {
  auto* impl = static_cast<IdaIntegrator::Impl*>(data);
  try {
    return impl->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), N_VGetArrayPointer(r));
  } catch (const std::exception& e) {
    impl->callback_error = std::string("the residual threw: ") + e.what();
  } catch (...) {
    impl->callback_error = "the residual threw an unknown exception";
  }
  return -1;
}

int IdaIntegrator::Impl::jacobian_trampoline(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp,
                                             N_Vector /*r*/, SUNMatrix jac, void* data, N_Vector,
                                             N_Vector, N_Vector) {
  auto* impl = static_cast<IdaIntegrator::Impl*>(data);
  try {
    if (SUNMatZero(jac) != SUNMAT_SUCCESS) {
      impl->callback_error = "SUNMatZero failed on the Jacobian";
      return -1;
    }
    return impl->jacobian(t, cj, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                          SUNDenseMatrix_Data(jac));
  } catch (const std::exception& e) {
    impl->callback_error = std::string("the Jacobian threw: ") + e.what();
  } catch (...) {
    impl->callback_error = "the Jacobian threw an unknown exception";
  }
  return -1;
}

void IdaIntegrator::Impl::error_handler(int code, const char* module, const char* function,
                                        char* message, void* data) {
  if (code >= 0) return;  // a warning (IDA_WARNING): not kept, and not printed either
  auto* impl = static_cast<IdaIntegrator::Impl*>(data);
  impl->ida_message = fmt::format("{} {}: {}", module ? module : "", function ? function : "",
                                  message ? message : "");
}

IdaStats IdaIntegrator::Impl::current() const {
  // Every getter's flag is checked; they fail only on a NULL memory, which cannot happen here.
  long steps = 0, res = 0, jac = 0, jac_res = 0, etf = 0, nni = 0, ncf = 0;
  auto ok = [](int flag, const char* call, bool linear_solver = false) {
    if (flag < 0)
      throw NumericalError(
          fmt::format("{} failed with flag {} ({})", call, flag, flag_name(flag, linear_solver)));
  };
  ok(IDAGetNumSteps(ida, &steps), "IDAGetNumSteps");
  ok(IDAGetNumResEvals(ida, &res), "IDAGetNumResEvals");
  ok(IDAGetNumJacEvals(ida, &jac), "IDAGetNumJacEvals", true);
  ok(IDAGetNumLinResEvals(ida, &jac_res), "IDAGetNumLinResEvals", true);
  ok(IDAGetNumErrTestFails(ida, &etf), "IDAGetNumErrTestFails");
  ok(IDAGetNumNonlinSolvIters(ida, &nni), "IDAGetNumNonlinSolvIters");
  ok(IDAGetNumNonlinSolvConvFails(ida, &ncf), "IDAGetNumNonlinSolvConvFails");
  IdaStats s = earlier;
  s.steps += steps;
  s.residual_evaluations += res;
  s.jacobian_evaluations += jac;
  s.jacobian_residual_evaluations += jac_res;
  s.error_test_failures += etf;
  s.nonlinear_iterations += nni;
  s.nonlinear_convergence_failures += ncf;
  return s;
}

IdaIntegrator::IdaIntegrator(std::size_t size, Residual residual, Jacobian jacobian,
                             const IdaSettings& settings, double t0, const std::vector<double>& y0,
                             const std::vector<double>& yp0)
    : impl_(std::make_unique<Impl>()) {
  if (size == 0) throw std::invalid_argument("IdaIntegrator: size must be >= 1 unknown");
  if (!residual) throw std::invalid_argument("IdaIntegrator: residual must be callable");
  if (!(settings.relative_tolerance > 0.0) || !std::isfinite(settings.relative_tolerance))
    throw std::invalid_argument(
        fmt::format("IdaIntegrator: relative_tolerance must be a finite number > 0, not {}",
                    settings.relative_tolerance));
  if (settings.absolute_tolerances.size() != size)
    throw std::invalid_argument(
        fmt::format("IdaIntegrator: absolute_tolerances needs {} values, not {}", size,
                    settings.absolute_tolerances.size()));
  for (double a : settings.absolute_tolerances)
    if (!(a > 0.0) || !std::isfinite(a))
      throw std::invalid_argument(
          fmt::format("IdaIntegrator: absolute_tolerances must be finite and > 0, not {}", a));
  if (settings.max_steps < 1)
    throw std::invalid_argument(
        fmt::format("IdaIntegrator: max_steps must be >= 1, not {}", settings.max_steps));
  if (settings.max_order < 1 || settings.max_order > 5)
    throw std::invalid_argument(
        fmt::format("IdaIntegrator: max_order must be in [1, 5], not {}", settings.max_order));
  if (y0.size() != size || yp0.size() != size)
    throw std::invalid_argument("IdaIntegrator: y0 and yp0 need one value per unknown");

  Impl& m = *impl_;
  m.n = size;
  m.residual = std::move(residual);
  m.jacobian = std::move(jacobian);
  m.t = t0;
  const auto length = static_cast<sunindextype>(size);
  // SUNDIALS 6 takes a NULL communicator here (7 takes SUN_COMM_NULL).
  m.check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  m.y = N_VNew_Serial(length, m.context);
  m.require(m.y, "N_VNew_Serial");
  m.yp = N_VNew_Serial(length, m.context);
  m.require(m.yp, "N_VNew_Serial");
  m.atol = N_VNew_Serial(length, m.context);
  m.require(m.atol, "N_VNew_Serial");
  m.copy_in(m.y, y0);
  m.copy_in(m.yp, yp0);
  m.copy_in(m.atol, settings.absolute_tolerances);
  m.ida = IDACreate(m.context);
  m.require(m.ida, "IDACreate");
  m.check(IDASetErrHandlerFn(m.ida, Impl::error_handler, impl_.get()), "IDASetErrHandlerFn");
  m.check(IDASetUserData(m.ida, impl_.get()), "IDASetUserData");
  m.check(IDAInit(m.ida, Impl::residual_trampoline, t0, m.y, m.yp), "IDAInit");
  m.check(IDASVtolerances(m.ida, settings.relative_tolerance, m.atol), "IDASVtolerances");
  m.check(IDASetMaxNumSteps(m.ida, settings.max_steps), "IDASetMaxNumSteps");
  m.check(IDASetMaxOrd(m.ida, settings.max_order), "IDASetMaxOrd");
  m.matrix = SUNDenseMatrix(length, length, m.context);
  m.require(m.matrix, "SUNDenseMatrix");
  m.solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
  m.require(m.solver, "SUNLinSol_Dense");
  m.check(IDASetLinearSolver(m.ida, m.solver, m.matrix), "IDASetLinearSolver", true);
  if (m.jacobian) m.check(IDASetJacFn(m.ida, Impl::jacobian_trampoline), "IDASetJacFn", true);
  m.copy_out();
}

IdaIntegrator::~IdaIntegrator() = default;

void IdaIntegrator::reinit(double t, const std::vector<double>& y, const std::vector<double>& yp) {
  Impl& m = *impl_;
  if (y.size() != m.n || yp.size() != m.n)
    throw std::invalid_argument("IdaIntegrator::reinit: y and yp need one value per unknown");
  m.earlier = m.current();  // IDAReInit zeroes IDA's counters: keep the running totals
  m.copy_in(m.y, y);
  m.copy_in(m.yp, yp);
  m.t = t;
  m.check(IDAReInit(m.ida, t, m.y, m.yp), "IDAReInit");
  ++m.earlier.reinitialisations;
  m.copy_out();
}

void IdaIntegrator::advance_to(double t_stop) {
  Impl& m = *impl_;
  if (!(t_stop > m.t) || !std::isfinite(t_stop))
    throw std::invalid_argument(
        fmt::format("IdaIntegrator::advance_to: t_stop = {} s must be after the current "
                    "time {} s",
                    t_stop, m.t));
  m.check(IDASetStopTime(m.ida, t_stop), "IDASetStopTime", false, &m.t);
  sunrealtype t_reached = m.t;
  const int flag = IDASolve(m.ida, t_stop, &t_reached, m.y, m.yp, IDA_NORMAL);
  if (flag < 0) {
    // The message gives the time IDA had reached; time(), y() and yp() stay those before the call.
    sunrealtype t_failed = t_reached;
    if (IDAGetCurrentTime(m.ida, &t_failed) < 0) t_failed = t_reached;
    const double at = t_failed;
    m.check(flag, "IDASolve", false, &at);
  }
  if (t_reached != t_stop)
    throw NumericalError(fmt::format(
        "IDASolve returned at t = {:.17g} s, not at its stop time {:.17g} s", t_reached, t_stop));
  m.t = t_stop;
  m.copy_out();
}

double IdaIntegrator::time() const {
  return impl_->t;
}
const std::vector<double>& IdaIntegrator::y() const {
  return impl_->y_copy;
}
const std::vector<double>& IdaIntegrator::yp() const {
  return impl_->yp_copy;
}
std::size_t IdaIntegrator::size() const {
  return impl_->n;
}
IdaStats IdaIntegrator::stats() const {
  return impl_->current();
}

void IdaIntegrator::set_stats(const IdaStats& total) {
  Impl& m = *impl_;
  const IdaStats now = m.current();  // earlier + IDA's own counts since the last IDAReInit
  IdaStats& e = m.earlier;
  e.steps = total.steps - (now.steps - e.steps);
  e.residual_evaluations =
      total.residual_evaluations - (now.residual_evaluations - e.residual_evaluations);
  e.jacobian_evaluations =
      total.jacobian_evaluations - (now.jacobian_evaluations - e.jacobian_evaluations);
  e.jacobian_residual_evaluations =
      total.jacobian_residual_evaluations -
      (now.jacobian_residual_evaluations - e.jacobian_residual_evaluations);
  e.error_test_failures =
      total.error_test_failures - (now.error_test_failures - e.error_test_failures);
  e.nonlinear_iterations =
      total.nonlinear_iterations - (now.nonlinear_iterations - e.nonlinear_iterations);
  e.nonlinear_convergence_failures =
      total.nonlinear_convergence_failures -
      (now.nonlinear_convergence_failures - e.nonlinear_convergence_failures);
  e.reinitialisations = total.reinitialisations;  // not among IDA's own counters
}

}  // namespace gannet::structure
