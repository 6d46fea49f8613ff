#pragma once
// The size of a run, estimated from its resolved case before anything is allocated: particles,
// wall nodes, time steps, frames and memory. A run that cannot fit in the machine's memory, or
// that would take absurdly many steps or frames (a typo such as time.end = 1e308 or
// output.vtk_interval = 1e-20), is refused with the estimate, unless the user asks for it
// (gannet run --allow-large).

#include <string>

#include "cases/case_def.hpp"

namespace gannet::cases {

/// More nominal time steps than this are refused (at a few ms a step, weeks of computing).
inline constexpr double kMaxSteps = 1e7;
/// More VTK frames than this are refused (a frame is a file of a few 100 kB).
inline constexpr double kMaxFrames = 1e6;

struct RunSize {
  double particles = 0.0;        ///< seeded at t = 0
  double wall_nodes = 0.0;       ///< of every target, at about the fluid spacing
  double steps = 0.0;            ///< end / dt, nominal
  double frames = 0.0;           ///< VTK frames asked for: end / vtk_interval + 1 (2 when 0)
  double memory = 0.0;           ///< the largest resident memory expected, bytes
  std::string heaviest;          ///< the target that needs the most memory of its own, if any
  double heaviest_memory = 0.0;  ///< what it needs, bytes
};

/// The estimate for a resolved case. The memory model (measured on the jet at h = 1, 0.5 and
/// 0.25 mm, docs/design.md "Limits"): 35 MB, plus per node (particle or wall node, with 30% more
/// particles than seeded for those added in a splash) 8 kB with FGMRES, and with UMFPACK 8 kB
/// plus 82 bytes times the square root of the node count (its LU's fill), plus what a target
/// needs besides (a beam's dense IDA Jacobian).
RunSize estimate_run_size(const CaseDef& def);

/// The memory this process may use now, bytes: the machine's available memory, or less under
/// a control group's limit; and the machine's total.
struct MachineMemory {
  double available = 0.0;
  double total = 0.0;
};
MachineMemory machine_memory();

/// Throws InputError (exit 2), with the estimate and the machine's memory, for a run that does
/// not fit in memory, or takes more than kMaxSteps steps or kMaxFrames frames; nothing when
/// `allow_large`.
void check_run_size(const CaseDef& def, bool allow_large);

}  // namespace gannet::cases
