#pragma once
// Running a resolved case: builds the fluid, the targets and the coupling, runs the time loop and
// writes every output of the README into the output folder.

#include <filesystem>

#include "cases/case_def.hpp"

namespace gannet::cases {

/// Runs `def` (resolved by resolve_case) into `out_dir`, creating it. Returns kExitSuccess, or
/// kExitNumerical after writing the last good state. Throws InputError when out_dir is unusable.
int run_case(const CaseDef& def, const std::filesystem::path& out_dir);

}  // namespace gannet::cases
