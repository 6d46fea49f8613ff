#pragma once
// Aitken's dynamic relaxation of a block Gauss-Seidel coupling (Irons and Tuck 1969; Kuettler
// and Wall 2008): x_{k+1} = x_k + omega_k r_k with r_k = H(x_k) - x_k, and
//   omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2,
// the secant step along the last two residuals. Each step's first iteration uses the initial
// omega, as preCICE does.

#include "coupling/accelerator.hpp"

namespace gannet::coupling {

struct AitkenDef {
  double initial_omega = 0.5;  ///< relaxation of each step's first iteration, in (0, 1]
};

class Aitken final : public Accelerator {
 public:
  /// @pre 0 < def.initial_omega <= 1.
  explicit Aitken(const AitkenDef& def);

  void begin_step() override;
  InterfaceVector next(const InterfaceVector& x, const InterfaceVector& h) override;
  void end_step(const InterfaceVector& x, const InterfaceVector& h) override;
  void reset() override;
  void write_state(serial::Writer& out) const override;
  void read_state(serial::Reader& in) override;

  /// The factor the last next() used.
  double omega() const { return omega_; }

 private:
  AitkenDef def_;
  double omega_;
  std::vector<double> last_residual_;  ///< r_{k-1}, in the interface vector's unit
  bool has_last_ = false;
};

}  // namespace gannet::coupling
