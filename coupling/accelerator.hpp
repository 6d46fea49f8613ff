#pragma once
// The acceleration of an implicit coupling: one small interface on the flat
// interface vectors, so that each algorithm is tested on a plain fixed-point problem x = H(x)
// with no fluid. Within a step, iteration k gives the fluid x_k; the structure answers H(x_k);
// the accelerator proposes x_{k+1}. Aitken (aitken.hpp) and IQN-ILS (iqn_ils.hpp) implement it.

#include <vector>

namespace gannet::serial {
class Writer;
class Reader;
}  // namespace gannet::serial

namespace gannet::coupling {

/// An interface vector: the same flat layout in every call, its size fixed for the run. In the
/// coupling loop: wall-node displacements from t = 0, m, then the wall-node velocities times
/// the nominal time step, m (Simulation::interface_size()).
using InterfaceVector = std::vector<double>;

class Accelerator {
 public:
  virtual ~Accelerator() = default;
  /// Starts the iterations of a new time step: forgets this step's iterates (IQN-ILS keeps the
  /// columns it reuses from past steps).
  virtual void begin_step() = 0;
  /// One iteration: `x` was given to the fluid, `h` = H(x) is what the structure gave back (same
  /// size). Returns the next iterate. @pre begin_step() was called for this step.
  virtual InterfaceVector next(const InterfaceVector& x, const InterfaceVector& h) = 0;
  /// Ends the step on its last pair (x, H(x)), converged or not, without proposing a new
  /// iterate. IQN-ILS keeps the step's columns for the next steps.
  virtual void end_step(const InterfaceVector& x, const InterfaceVector& h) = 0;
  /// Forgets everything, the reused columns of past steps included: after a failed step, which
  /// is retried with a smaller time step.
  virtual void reset() = 0;
  /// Writes everything it carries from one step to the next (IQN-ILS: its columns) into a run's
  /// checkpoint, bit for bit (common/serial.hpp).
  virtual void write_state(serial::Writer& out) const = 0;
  /// Reads what write_state() wrote, into an accelerator of the same definition, which then
  /// proposes exactly what the one that wrote it would have. Throws serial::FormatError.
  virtual void read_state(serial::Reader& in) = 0;
};

/// The relative interface residual ||h - x|| / max(||h||, floor) (Euclidean norms, in the
/// vectors' unit); 0 when h == x. `floor` (same unit, >= 0) keeps it finite when h is zero.
double relative_residual(const InterfaceVector& x, const InterfaceVector& h, double floor);

}  // namespace gannet::coupling
