#pragma once
// Probe profiles: a quantity sampled along a line (a wall, a cut), one CSV file per output time.

#include <filesystem>
#include <span>
#include <string>

namespace gannet::postproc {

/// Writes columns s,x,y,p to `path` atomically: s the arc length along the probe, m; x, y the
/// sample positions, m; p the pressure, Pa. The four spans must have the same size (else
/// std::invalid_argument) and finite values (else std::domain_error); std::runtime_error on I/O.
void write_profile_csv(const std::filesystem::path& path, std::span<const double> s,
                       std::span<const double> x, std::span<const double> y,
                       std::span<const double> p);

/// "<probe>_<time in µs, rounded, at least 8 digits>.csv", e.g. ("wall", 5.1e-3 s) ->
/// "wall_00005100.csv". time_s >= 0 and finite, probe a non-empty name without '/' or '\\';
/// throws std::invalid_argument otherwise.
std::string profile_file_name(const std::string& probe, double time_s);

}  // namespace gannet::postproc
