#pragma once
// The plots of `gannet validate`: a python3 script of validation/plots/ per plot, drawing the CSV
// files of a study into its PNG with matplotlib. No check depends on a plot.

#include <filesystem>
#include <string>
#include <vector>

#include "validation/report.hpp"

namespace gannet::validation {

/// A plot to make: its report entry, and the script that draws it.
struct PlotJob {
  PlotEntry entry;
  std::string script;  ///< validation/plots/<script>
};

/// Runs each plot's script on its CSVs in `out` (the report's folder), with its output in
/// out/plots.log; a plot that cannot be made says why in its entry. Finds the scripts in
/// $GANNET_PLOTS_DIR, else in data_dir()/plots beside the program (common/version.hpp), and python3
/// in $GANNET_PYTHON, else the first of python3 and /usr/bin/python3 that imports matplotlib and
/// numpy. Returns the note on how the plots were made, or why they were skipped.
std::string make_plots(const std::filesystem::path& out, std::vector<PlotJob>& plots);

}  // namespace gannet::validation
