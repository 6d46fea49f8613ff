#pragma once
// Interface quasi-Newton with an approximation of the inverse Jacobian by least squares
// (IQN-ILS; Degroote, Bathe and Vierendeels 2009), as preCICE and CoCoNuT have it. With
// r_k = H(x_k) - x_k, the columns are the differences of successive iterates of this step and
// of the last `reuse` steps, newest first: V = [r_{i+1} - r_i], W = [H(x_{i+1}) - H(x_i)]. The
// next iterate is
//   x_{k+1} = H(x_k) + W c,  c = argmin |V c + r_k|,
// solved by a QR decomposition of V. Building it (modified Gram-Schmidt, newest column first)
// drops every column whose part orthogonal to the newer ones is under `filter` times its norm
// (the QR2 filter of Haelterman et al. 2016), so nearly dependent columns never reach the
// solve. With no column yet, x_{k+1} = x_k + omega r_k.

#include <cstddef>
#include <memory>

#include "coupling/accelerator.hpp"

namespace gannet::coupling {

struct IqnIlsDef {
  double initial_omega = 0.5;  ///< relaxation of an iteration with no column, in (0, 1]
  int reuse = 5;               ///< past steps whose columns are reused, >= 0 (0: this step's only)
  double filter = 1e-2;        ///< QR2 filter limit, in (0, 1)
};

class IqnIls final : public Accelerator {
 public:
  /// @pre 0 < initial_omega <= 1, reuse >= 0, 0 < filter < 1.
  explicit IqnIls(const IqnIlsDef& def);
  ~IqnIls() override;

  void begin_step() override;
  InterfaceVector next(const InterfaceVector& x, const InterfaceVector& h) override;
  void end_step(const InterfaceVector& x, const InterfaceVector& h) override;
  void reset() override;
  void write_state(serial::Writer& out) const override;
  void read_state(serial::Reader& in) override;

  /// The columns kept, filtered, after the last next() or end_step().
  std::size_t columns() const;
  /// Columns the filter has dropped since construction.
  std::size_t dropped() const { return dropped_; }

 private:
  struct Columns;
  struct Factors;
  /// Filters the columns and factors V = QR.
  Factors factor();
  /// Adds the column of the pair (r, h) against the last pair of this step, and keeps the pair.
  void record(const InterfaceVector& x, const InterfaceVector& h);

  IqnIlsDef def_;
  std::unique_ptr<Columns> columns_;
  long step_ = 0;  ///< steps ended so far; tags the columns of the current step
  std::size_t dropped_ = 0;
};

}  // namespace gannet::coupling
