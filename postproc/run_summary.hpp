#pragma once
// The summary of a finished run, measured on its history.csv: the peak and the plateau pressure at
// each point probe, the impulse on each target, the final fragments and the momentum balance. One
// row of `gannet sweep`'s sweep.csv per run. Plain inputs: the case's reference quantities come
// from the caller (cases/sweep.cpp), so that postproc/ stays free of the case format.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/vec2.hpp"
#include "postproc/time_series.hpp"

namespace gannet::postproc {

/// What a run is measured against, from the case as run.
struct SummaryInputs {
  std::vector<std::string> probes;   ///< point probes: history columns <probe>.p, Pa
  std::vector<std::string> targets;  ///< targets: history columns <target>.fx, .fy, N/m
  Vec2 direction{0.0, -1.0};         ///< the moving body's direction of motion (unit)
  double speed = 0.0;                ///< u0, its initial speed, m/s (>= 0)
  double density = 0.0;              ///< rho, kg/m³ (> 0)
  double extent = 0.0;               ///< L, its length along its motion, m: T = L / u0
  double plateau_from = 0.3;         ///< the plateau window's start after first contact, x T
  double plateau_to = 0.7;           ///< its end, x T (> plateau_from)
};

/// One point probe's pressure.
struct ProbeSummary {
  std::string name;
  double first_contact_t = kNone;  ///< the first time its pressure is not 0, s
  double peak_p = kNone;           ///< the largest pressure, Pa
  double peak_t = kNone;           ///< its time, s
  /// The time mean over [t0 + plateau_from T, t0 + plateau_to T], t0 its first contact, Pa;
  /// kNone when the run ends before that window does or the body does not move.
  double plateau_p = kNone;
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
};

/// One target's impulse: the sum over the steps of the fluid's force times the step, N s/m.
struct TargetSummary {
  std::string name;
  double impulse_x = 0.0, impulse_y = 0.0;
};

struct RunSummary {
  double speed = 0.0;      ///< u0, m/s (SummaryInputs::speed)
  double end_time = 0.0;   ///< the last row's t, s
  double steps = 0.0;      ///< the last row's step
  double fragments = 0.0;  ///< the fluid's fragments in the last row
  std::vector<ProbeSummary> probes;
  std::vector<TargetSummary> targets;
  /// (the targets' impulse along the direction + the fluid's momentum along it at the end) /
  /// (rho A(0) u0): 1 when the targets took what the fluid lost; NaN when u0 = 0.
  double momentum_balance = ProbeSummary::kNone;
};

/// Measures `history` (a run's history.csv) with `inputs`. Throws std::out_of_range naming a
/// column the history lacks, std::invalid_argument when it has no row.
RunSummary summarize_run(const Table& history, const SummaryInputs& inputs);

/// The summary as named columns, in a fixed order: speed, end_time, steps, fragments, then
/// <probe>.first_contact_t, .peak_p, .peak_t, .plateau_p, then <target>.impulse_x, .impulse_y,
/// then momentum_balance. Units in the README ("gannet sweep").
std::vector<std::pair<std::string, double>> summary_columns(const RunSummary& summary);

}  // namespace gannet::postproc
