#pragma once
// What `gannet render` reads of a run (render.cpp): the DataSet entries of a .pvd series, the
// case name of case.resolved.toml, and the fluid and target VTK files, each damaged or missing
// file an InputError naming it. Internal to gannet_postproc: VTK types appear here, unlike in
// render.hpp.

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <filesystem>
#include <string>
#include <vector>

#include "postproc/render.hpp"

namespace gannet::postproc {

/// One DataSet entry of a .pvd series.
struct PvdEntry {
  double time_s;
  std::filesystem::path file;  // absolute, or relative to the working folder
};

/// The DataSet entries of a .pvd, in file order; files resolved against the .pvd's folder.
std::vector<PvdEntry> read_pvd(const std::filesystem::path& pvd);

/// The case name under [case] in case.resolved.toml, or `fallback`.
std::string read_case_name(const std::filesystem::path& toml, const std::string& fallback);

/// The name of the fluid file's point array that holds `f`.
const char* field_array(RenderField f);

/// A fluid file read back, with what the renderer needs of it.
struct FluidData {
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  std::vector<char> particle;  ///< per node: a fluid particle (not a wall node)
  std::vector<int> fragment;   ///< per node: its stable fragment id, -1 for none
  std::vector<double> value;   ///< per node: p (Pa) or |u| (m/s); empty for fragments
};

/// The fluid file `file` (a .vtu of the runner) with the values of `field`; throws InputError
/// (exit 2) naming the file when it is empty, cut short, damaged or lacks the point array.
FluidData read_fluid(const std::filesystem::path& file, RenderField field);

/// The targets file `file` (a .vtp of the runner); throws InputError (exit 2) naming the file
/// when it is empty, cut short or damaged.
vtkSmartPointer<vtkPolyData> read_targets(const std::filesystem::path& file);

}  // namespace gannet::postproc
