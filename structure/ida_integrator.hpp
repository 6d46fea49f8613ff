#pragma once
// SUNDIALS IDA 6.4 behind a small gannet class (as MFEM's linalg/sundials.hpp):
// a residual F(t, y, y') = 0 on a serial N_Vector with a dense matrix and linear solver. It owns
// the SUNContext and the IDA memory, checks every return flag, and throws NumericalError naming
// the failing call. No SUNDIALS header leaks out of ida_integrator.cpp.

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace gannet::structure {

/// IDA's counters, summed over every integration since construction (IDAReInit resets IDA's own).
struct IdaStats {
  long steps = 0;                 ///< internal time steps taken
  long residual_evaluations = 0;  ///< calls of F for the nonlinear solves
  long jacobian_evaluations = 0;  ///< dense Jacobian evaluations (analytic or difference quotient)
  /// calls of F for difference-quotient Jacobians (0 when analytic)
  long jacobian_residual_evaluations = 0;
  long error_test_failures = 0;             ///< steps rejected by the local error test
  long nonlinear_iterations = 0;            ///< Newton iterations
  long nonlinear_convergence_failures = 0;  ///< steps whose Newton iteration did not converge
  long reinitialisations = 0;               ///< IDAReInit calls
};

/// What IDA is given once, at construction.
struct IdaSettings {
  double relative_tolerance = 1e-6;         ///< IDA's rtol, > 0 (dimensionless)
  std::vector<double> absolute_tolerances;  ///< IDA's atol per unknown, > 0, in that unknown's unit
  long max_steps = 100000;                  ///< internal steps allowed in one advance_to(), >= 1
  int max_order = 5;                        ///< the highest BDF order IDA may use, in [1, 5]
};

/// IDA on F(t, y, y') = 0, integrated with its own variable order and step control.
class IdaIntegrator {
 public:
  /// F(t, y, y') into r, each array of size(). Returns 0 on success, > 0 for a recoverable failure
  /// (IDA retries with a smaller step), < 0 to stop. An exception is caught and stops IDA.
  using Residual = std::function<int(double t, const double* y, const double* yp, double* r)>;
  /// dF/dy + cj dF/dy' into j, column-major size() x size(), preset to zero. Same return codes.
  using Jacobian =
      std::function<int(double t, double cj, const double* y, const double* yp, double* j)>;

  /// @param size the number of unknowns, >= 1
  /// @param jacobian empty for IDA's difference quotients
  /// @param t0 the initial time, s; y0 and yp0 a consistent initial state (F(t0, y0, yp0) = 0)
  /// @pre valid settings (else std::invalid_argument). A SUNDIALS call that fails throws
  /// NumericalError naming it.
  IdaIntegrator(std::size_t size, Residual residual, Jacobian jacobian, const IdaSettings& settings,
                double t0, const std::vector<double>& y0, const std::vector<double>& yp0);
  ~IdaIntegrator();
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  /// Restarts IDA (IDAReInit) at t (s) from a consistent y, yp: order 1, a fresh step size.
  void reinit(double t, const std::vector<double>& y, const std::vector<double>& yp);
  /// Integrates to t_stop (s, > time()) with IDA_NORMAL and t_stop as IDA's stop time, so the
  /// state is IDA's own at t_stop, not an interpolation. Throws NumericalError when IDASolve fails;
  /// time(), y() and yp() then stay those before the call, and reinit() must come next.
  void advance_to(double t_stop);

  /// The current time, s.
  double time() const;
  /// The state y at time(), in the units of the residual's unknowns.
  const std::vector<double>& y() const;
  /// Its time derivative y' at time(), per second.
  const std::vector<double>& yp() const;
  /// The number of unknowns.
  std::size_t size() const;
  /// IDA's counters, summed since construction.
  IdaStats stats() const;
  /// Makes stats() give `total` from now on, the later counts added to it: for a run resumed
  /// from a checkpoint, whose integrator is new.
  void set_stats(const IdaStats& total);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gannet::structure
