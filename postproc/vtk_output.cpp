#include "postproc/vtk_output.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cerrno>
#include <limits>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "postproc/output_file.hpp"

namespace gannet::postproc {

namespace {

// Silences the error messages a VTK object would print; the writer's error code says what failed.
class ErrorSink : public vtkCommand {
 public:
  static ErrorSink* New() { return new ErrorSink; }
  void Execute(vtkObject*, unsigned long, void*) override {}
};

// Writes the writer's input to `path` atomically, in binary appended zlib-compressed form.
void write_xml(const std::filesystem::path& path, vtkXMLWriter& writer) {
  detail::write_with(path, [&](const std::filesystem::path& tmp) {
    vtkNew<ErrorSink> sink;
    const auto writer_tag = writer.AddObserver(vtkCommand::ErrorEvent, sink);
    const auto executive_tag = writer.GetExecutive()->AddObserver(vtkCommand::ErrorEvent, sink);
    writer.SetFileName(tmp.c_str());
    writer.SetDataModeToAppended();
    writer.EncodeAppendedDataOff();
    writer.SetCompressorTypeToZLib();
    const int ok = writer.Write();
    writer.GetExecutive()->RemoveObserver(executive_tag);
    writer.RemoveObserver(writer_tag);
    const auto code = writer.GetErrorCode();
    if (ok != 1 || code != vtkErrorCode::NoError) {
      // The frame's data were checked before; what fails now is the disk or the folder.
      if (code == vtkErrorCode::OutOfDiskSpaceError) throw_write_error(path, ENOSPC);
      throw EnvironmentError(fmt::format("cannot write '{}': {}", path.string(),
                                         code != vtkErrorCode::NoError
                                             ? vtkErrorCode::GetStringFromErrorCode(code)
                                             : "the VTK writer failed"));
    }
  });
}

void require_size(std::size_t size, std::size_t expected, const char* what, const char* of) {
  if (size != expected) {
    throw std::invalid_argument(
        fmt::format("{}: {} has {} entries, expected {} (one per node)", of, what, size, expected));
  }
}

vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, std::span<const double> a,
                                             std::span<const double> b) {
  auto v = vtkSmartPointer<vtkDoubleArray>::New();
  v->SetName(name);
  v->SetNumberOfComponents(3);
  v->SetNumberOfTuples(static_cast<vtkIdType>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t[3] = {a[i], b[i], 0.0};
    v->SetTypedTuple(static_cast<vtkIdType>(i), t);
  }
  return v;
}

}  // namespace

void write_fluid_vtu(const std::filesystem::path& path, const FluidFrame& frame) {
  const std::size_t n = frame.x.size();
  constexpr const char* of = "fluid frame";
  require_size(frame.y.size(), n, "y", of);
  require_size(frame.vx.size(), n, "vx", of);
  require_size(frame.vy.size(), n, "vy", of);
  require_size(frame.p.size(), n, "p", of);
  require_size(frame.free_surface.size(), n, "free_surface", of);
  require_size(frame.fragment.size(), n, "fragment", of);
  require_size(frame.id.size(), n, "id", of);
  if (frame.triangles.size() % 3 != 0) {
    throw std::invalid_argument(fmt::format(
        "fluid frame: triangles has {} indices, not a multiple of 3", frame.triangles.size()));
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), frame.x[i], frame.y[i], 0.0);
  }

  const std::size_t n_tri = frame.triangles.size() / 3;
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(n_tri + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(frame.triangles.size()));
  for (std::size_t k = 0; k <= n_tri; ++k) {
    offsets->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(3 * k));
  }
  for (std::size_t k = 0; k < frame.triangles.size(); ++k) {
    const int node = frame.triangles[k];
    if (node < 0 || static_cast<std::size_t>(node) >= n) {
      throw std::invalid_argument(
          fmt::format("fluid frame: triangle {} has node {}, outside [0, {})", k / 3, node, n));
    }
    connectivity->SetValue(static_cast<vtkIdType>(k), node);
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_TRIANGLE, cells);

  vtkNew<vtkDoubleArray> pressure;
  pressure->SetName("pressure");
  vtkNew<vtkUnsignedCharArray> free_surface;
  free_surface->SetName("free_surface");
  vtkNew<vtkIntArray> fragment;
  fragment->SetName("fragment");
  vtkNew<vtkTypeInt64Array> ids;
  ids->SetName("id");
  ids->SetNumberOfValues(static_cast<vtkIdType>(n));
  pressure->SetNumberOfValues(static_cast<vtkIdType>(n));
  free_surface->SetNumberOfValues(static_cast<vtkIdType>(n));
  fragment->SetNumberOfValues(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    pressure->SetValue(id, frame.p[i]);
    free_surface->SetValue(id, frame.free_surface[i] != 0 ? 1 : 0);
    fragment->SetValue(id, frame.fragment[i]);
    ids->SetValue(id, frame.id[i]);
  }
  auto* point_data = grid->GetPointData();
  point_data->AddArray(vector_array("velocity", frame.vx, frame.vy));
  point_data->AddArray(pressure);
  point_data->AddArray(free_surface);
  point_data->AddArray(fragment);
  point_data->AddArray(ids);

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  write_xml(path, *writer);
}

void write_polylines_vtp(const std::filesystem::path& path, const std::vector<Polyline>& lines) {
  std::size_t n = 0;
  bool any_force = false;
  for (std::size_t j = 0; j < lines.size(); ++j) {
    const auto& line = lines[j];
    const auto of = fmt::format("polyline {} '{}'", j, line.name);
    require_size(line.y.size(), line.x.size(), "y", of.c_str());
    if (line.x.size() < 2) {
      throw std::invalid_argument(
          fmt::format("{}: {} nodes, at least 2 needed", of, line.x.size()));
    }
    if (!line.fx.empty() || !line.fy.empty()) {
      require_size(line.fx.size(), line.x.size(), "fx", of.c_str());
      require_size(line.fy.size(), line.x.size(), "fy", of.c_str());
      any_force = true;
    }
    n += line.x.size();
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> target;
  target->SetName("target");
  vtkNew<vtkStringArray> name;
  name->SetName("name");
  vtkNew<vtkDoubleArray> force;
  force->SetName("force");
  force->SetNumberOfComponents(3);
  if (any_force) force->SetNumberOfTuples(static_cast<vtkIdType>(n));

  constexpr double no_data = std::numeric_limits<double>::quiet_NaN();
  std::vector<vtkIdType> ids;
  vtkIdType first = 0;
  for (std::size_t j = 0; j < lines.size(); ++j) {
    const auto& line = lines[j];
    const auto m = static_cast<vtkIdType>(line.x.size());
    const bool has_force = !line.fx.empty();
    ids.clear();
    for (vtkIdType i = 0; i < m; ++i) {
      const auto k = static_cast<std::size_t>(i);
      points->SetPoint(first + i, line.x[k], line.y[k], 0.0);
      ids.push_back(first + i);
      if (any_force) {
        const double f[3] = {has_force ? line.fx[k] : no_data, has_force ? line.fy[k] : no_data,
                             has_force ? 0.0 : no_data};
        force->SetTypedTuple(first + i, f);
      }
    }
    if (line.closed) ids.push_back(first);
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    target->InsertNextValue(static_cast<int>(j));
    name->InsertNextValue(line.name);
    first += m;
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(cells);
  poly->GetCellData()->AddArray(target);
  poly->GetCellData()->AddArray(name);
  if (any_force) poly->GetPointData()->AddArray(force);

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  write_xml(path, *writer);
}

}  // namespace gannet::postproc
