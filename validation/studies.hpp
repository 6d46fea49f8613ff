#pragma once
// The studies of `gannet validate` (docs/validation.md), and the
// context they share: the plan whose runs they measure, and the checks and plots they add. Each
// family is a file of its own: jets.cpp (speed, similarity, convergence, profile), birds.cpp,
// symmetry.cpp (the leading edge, and the mirrored runs), dam_break.cpp, gate.cpp,
// compressible.cpp (the weakly compressible piston), and
// bookkeeping.cpp (every run: completion, area, momentum, lateral impulse, retried steps).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "validation/plan.hpp"
#include "validation/plots.hpp"
#include "validation/report.hpp"

namespace gannet::validation {

// ---------------------------------------------------------------------------------------------
// The studies' parameters (docs/validation.md).

inline const std::vector<double> kSpeeds{10.0, 25.0, 50.0, 100.0, 200.0, 400.0};  ///< m/s
inline const std::vector<double> kQuickSpeeds{10.0, 100.0};                       ///< m/s
inline const std::vector<double> kQuickLongSpeeds{10.0};  ///< m/s, the long jet with --quick
inline const std::vector<int> kSpacings{10, 20, 40};      ///< L/h of the convergence study
inline const std::vector<int> kQuickSpacings{10, 20};     ///< L/h, --quick
constexpr int kSpacing = 20;                              ///< L/h of the speed and profile studies
constexpr double kConvergenceSpeed = 10.0;                ///< m/s
constexpr double kProfileSpeed = 10.0;                    ///< m/s
constexpr double kPlateauFrom = 0.3, kPlateauTo = 0.7;    ///< the plateau window, multiples of T
constexpr double kPlateauTolerance = 0.03;        ///< docs/validation.md: within 3% of ½ rho u0²
constexpr double kStagnationTolerance = 0.10;     ///< docs/validation.md: p_S within 10%
constexpr double kSimilarityTolerance = 0.03;     ///< largest plateau difference, of ½ rho u0²
constexpr double kProfileRange = 1.5;             ///< |x| < 1.5 L
constexpr double kProfileTolerance = 0.05;        ///< free slip, of p0 = ½ rho u0²
constexpr double kNoSlipProfileTolerance = 0.10;  ///< no slip, of p0
constexpr double kAreaTolerance = 0.01;           ///< docs/validation.md: area within 1%
constexpr double kMomentumTolerance = 0.01;       ///< momentum balance, of rho A u0
constexpr double kLateralTolerance = 0.002;       ///< plate runs: lateral over normal impulse
constexpr double kRetryJumpTolerance = 0.5;       ///< a retried step's extra jump, of ½ rho u0²
constexpr double kBirdPlateauTolerance = 0.15;    ///< bird plateau within 15% of P_s
constexpr double kBirdDropLevel = 0.5;            ///< the drop: p/P_s below this
constexpr double kImpactSkip = 0.05;              ///< the impact peak's window, multiple of T
constexpr double kWaterSoundSpeed = 1483.0;     ///< c0 of water, m/s (docs/validation.md, Wilbeck)
constexpr double kGatePeakXTolerance = 0.20;    ///< horizontal tip peak, of the experiment's
constexpr double kGatePeakYTolerance = 0.25;    ///< vertical tip peak, of the experiment's
constexpr double kGatePeakFrom = 0.09;          ///< the horizontal peak's window, s
constexpr double kGatePeakTo = 0.22;            ///< (the experiment's flat maximum), s
constexpr double kGateLateFrom = 0.2;           ///< the late phase, s
constexpr double kGateLateTo = 0.36;            ///< s
constexpr double kEdgeLateralTolerance = 0.01;  ///< leading edge: lateral impulse, of m u0
constexpr double kEdgeHalfShare = 0.45;         ///< each half's least share of the bird's area
constexpr double kEdgeAreaTolerance = 0.02;     ///< the halves' areas, of each other
constexpr double kEdgeMirrorTolerance = 2.0;    ///< the halves' centroids mirrored, multiple of h
constexpr double kEdgeHalvesMin = 0.45;         ///< REFERENCE: each half 45-55% of the area
constexpr double kEdgeHalvesMax = 0.55;
constexpr double kEdgeHalvesTogether = 0.90;                   ///< and both at least 90%
inline const std::vector<double> kPistonSpeeds{100.0, 300.0};  ///< m/s
constexpr double kShockTolerance = 0.05;  ///< the piston: p1 within 5%, the shock within 5% of H

/// What the studies add, in report order.
struct Results {
  std::vector<Check> checks;
  std::vector<PlotJob> plots;
};

/// The studies: each reads its runs of the plan, writes its CSVs into the output folder, and
/// adds its checks and its plots to the results. @pre every run of the plan has been read back.
class Studies {
 public:
  Studies(const std::filesystem::path& out_dir, Plan& plan, Results& results)
      : out_(out_dir), plan_(plan), res_(results) {}

  /// Writes `text` into the output folder's `file`, atomically.
  void write(const std::string& file, const std::string& text) {
    write_file_atomically(out_ / file, text);
  }

  /// The jet's p_S at each speed of `standard` (the case's jet, H = 5 L) and its plateau at
  /// each speed of `long_jets` (H = 10 L), each with the other reported (jets.cpp).
  void speed(const std::vector<std::size_t>& standard, const std::vector<std::size_t>& long_jets);
  /// The jet's curves at every speed of `runs`, in similarity variables (jets.cpp).
  void similarity(const std::vector<std::size_t>& runs);
  /// The jet at the spacings L/h = `l_over_h`, one per run of `runs` (jets.cpp).
  void convergence(const std::vector<std::size_t>& runs, const std::vector<int>& l_over_h);
  /// The wall pressure at T/2 of the long free-slip jet `slip` and of the long no-slip jet
  /// `no_slip` against the exact steady planar jet (jets.cpp).
  void profile(std::size_t slip, std::size_t no_slip);
  /// The symmetric leading edge `edge`: its lateral impulse, its two halves; the off-axis case
  /// `offset` against its mirror image `mirrored` (symmetry.cpp).
  void symmetry(std::size_t edge, std::size_t offset, std::size_t mirrored);
  /// The weakly compressible piston at each speed of `runs` against Rankine-Hugoniot
  /// (compressible.cpp).
  void piston(const std::vector<std::size_t>& runs);
  /// The dam break's front against Martin and Moyce 1952 (dam_break.cpp).
  void dam_break(std::size_t index);
  /// The hemispherical and the flat-ended bird (birds.cpp).
  void birds(std::size_t hemi, std::size_t flat);
  /// The dam break through the elastic gate against Antoci et al. 2007 (gate.cpp).
  void gate(std::size_t index);
  /// Every run of the plan: it completes, its area, its momentum (bookkeeping.cpp).
  void bookkeeping();

 private:
  /// A jet's wall pressure at T/2 (jets.cpp).
  struct WallProfile {
    std::vector<double> x, p;  ///< x/L, p/(½ rho u0²)
    double t = 0.0;            ///< the profile's time, s
    std::string csv;
  };
  WallProfile wall_profile(const Run& r, std::string header) const;
  void momentum(const Run& r);
  void lateral(const Run& r);
  void retried_steps(const Run& r);

  std::filesystem::path out_;
  Plan& plan_;
  Results& res_;
};

}  // namespace gannet::validation
