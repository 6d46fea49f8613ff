// render_run (render.hpp): PNG frames of a run with VTK, off screen under an X display, and an
// animation of them with ffmpeg or ImageMagick.

#include "postproc/render.hpp"

#include <fmt/format.h>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/subprocess.hpp"
#include "postproc/xvfb.hpp"

namespace gannet::postproc {

namespace fs = std::filesystem;

RenderField parse_render_field(const std::string& name) {
  if (name == "pressure") return RenderField::kPressure;
  if (name == "velocity") return RenderField::kVelocity;
  if (name == "fragment") return RenderField::kFragment;
  throw std::invalid_argument(
      fmt::format("unknown field '{}': use pressure, velocity or fragment", name));
}

namespace {

constexpr const char* kScalarName = "gannet_render_scalar";

struct PvdEntry {
  double time_s;
  fs::path file;  // absolute, or relative to the working folder
};

std::string xml_unescape(std::string s) {
  const std::array<std::pair<const char*, const char*>, 5> table{
      {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}}};
  for (const auto& [from, to] : table) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, std::strlen(from), to);
  }
  return s;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The DataSet entries of a .pvd, in file order; files resolved against the .pvd's folder.
std::vector<PvdEntry> read_pvd(const fs::path& pvd) {
  const std::string text = read_text(pvd);
  std::vector<PvdEntry> out;
  const std::regex dataset(R"(<DataSet\b([^>]*)>)");
  const std::regex timestep(R"(\btimestep\s*=\s*"([^"]*)\")");
  const std::regex file(R"(\bfile\s*=\s*"([^"]*)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1].str();
    std::smatch t, f;
    if (!std::regex_search(attrs, f, file)) continue;
    double time = 0.0;
    if (std::regex_search(attrs, t, timestep)) {
      try {
        time = std::stod(xml_unescape(t[1].str()));
      } catch (const std::exception&) {
        throw InputError({pvd.string(), 0}, "",
                         fmt::format("timestep '{}' is not a number", t[1].str()),
                         "Re-run the case to rewrite the file");
      }
    }
    fs::path p = xml_unescape(f[1].str());
    if (p.is_relative()) p = pvd.parent_path() / p;
    out.push_back({time, p});
  }
  return out;
}

/// The case name under [case] in case.resolved.toml, or `fallback`.
std::string read_case_name(const fs::path& toml, const std::string& fallback) {
  std::istringstream in(read_text(toml));
  std::string line;
  bool in_case = false;
  const std::regex name_re(R"(^\s*name\s*=\s*"([^"]*)\")");
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '[') {
      in_case = line.compare(first, 6, "[case]") == 0;
      continue;
    }
    std::smatch m;
    if (in_case && std::regex_search(line, m, name_re)) return m[1].str();
  }
  return fallback;
}

const char* field_array(RenderField f) {
  switch (f) {
    case RenderField::kPressure:
      return "pressure";
    case RenderField::kVelocity:
      return "velocity";
    case RenderField::kFragment:
      return "fragment";
  }
  return "pressure";
}

std::string field_title(RenderField f) {
  switch (f) {
    case RenderField::kPressure:
      return "pressure [Pa]";
    case RenderField::kVelocity:
      return "velocity [m/s]";  // its magnitude
    case RenderField::kFragment:
      return "fragment id [-]";
  }
  return {};
}

/// Collects the errors VTK reports on an object, which it would otherwise print raw.
class ErrorSink : public vtkCommand {
 public:
  static ErrorSink* New() { return new ErrorSink; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (first.empty() && data != nullptr) first = static_cast<const char*>(data);
  }
  std::string first;
};

/// VTK's own text of an error: the line after "ERROR: In <file>, line <n>", without the object's
/// address.
std::string vtk_reason(const std::string& raw) {
  std::istringstream in(raw);
  std::string line, reason;
  while (std::getline(in, line))
    if (!line.empty() && line.rfind("ERROR:", 0) != 0) {
      reason = line;
      break;
    }
  const std::size_t colon = reason.find("): ");
  if (colon != std::string::npos) reason = reason.substr(colon + 3);
  while (!reason.empty() && (reason.back() == ' ' || reason.back() == '.')) reason.pop_back();
  return reason;
}

/// Reads `file` with `reader`, VTK's messages kept quiet; throws InputError (exit 2) naming the
/// file when it is empty, cut short or not a VTK XML file of `what`.
void read_quietly(vtkXMLReader& reader, const fs::path& file, const char* what) {
  const std::string fix =
      "Re-run the case to rewrite its output (gannet run CASE --out DIR), or remove the frame's "
      "DataSet line from the .pvd";
  std::error_code ec;
  if (fs::file_size(file, ec) == 0 && !ec)
    throw InputError({file.string(), 0}, "", fmt::format("the {} file is empty (0 bytes)", what),
                     fix);
  // A whole VTK XML file ends with its closing tag; VTK reads a file cut inside its appended
  // binary data without a word, and would draw what it made of it.
  {
    std::ifstream in(file, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    std::string tail(static_cast<std::size_t>(std::min<std::streamoff>(size, 64)), '\0');
    in.seekg(size - static_cast<std::streamoff>(tail.size()));
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    if (!in || tail.find("</VTKFile>") == std::string::npos)
      throw InputError(
          {file.string(), 0}, "",
          fmt::format("the {} file is cut short: it does not end with </VTKFile>", what), fix);
  }
  vtkNew<ErrorSink> sink;
  reader.SetFileName(file.c_str());
  reader.AddObserver(vtkCommand::ErrorEvent, sink);
  reader.GetExecutive()->AddObserver(vtkCommand::ErrorEvent, sink);
  const vtkTypeBool display = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();  // the XML parser inside reports to no observer
  const int ok = reader.GetExecutive()->Update();
  vtkObject::SetGlobalWarningDisplay(display);
  if (ok != 1 || !sink->first.empty())
    throw InputError(
        {file.string(), 0}, "",
        fmt::format("cannot read the {} file: it is cut short or damaged{}", what,
                    sink->first.empty() ? "" : " (VTK: " + vtk_reason(sink->first) + ")"),
        fix);
}

vtkSmartPointer<vtkUnstructuredGrid> read_fluid(const fs::path& file, RenderField field) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  read_quietly(*reader, file, "fluid");
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  const std::string fix = "Re-run the case to rewrite its output, or pick another run folder";
  if (grid == nullptr) throw InputError({file.string(), 0}, "", "cannot read the fluid file", fix);
  if (grid->GetNumberOfPoints() == 0) return grid;
  vtkDataArray* a = grid->GetPointData()->GetArray(field_array(field));
  if (a == nullptr)
    throw InputError({file.string(), 0}, "",
                     fmt::format("the fluid file has no point array '{}'", field_array(field)),
                     fix);
  vtkNew<vtkDoubleArray> s;
  s->SetName(kScalarName);
  s->SetNumberOfTuples(a->GetNumberOfTuples());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    double v = a->GetComponent(i, 0);
    if (field == RenderField::kVelocity) {
      double m2 = 0.0;
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
        m2 += a->GetComponent(i, c) * a->GetComponent(i, c);
      v = std::sqrt(m2);
    }
    s->SetValue(i, v);
  }
  grid->GetPointData()->AddArray(s);
  return grid;
}

vtkSmartPointer<vtkPolyData> read_targets(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  read_quietly(*reader, file, "targets");
  vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
  if (poly == nullptr)
    throw InputError({file.string(), 0}, "", "cannot read the targets file",
                     "Re-run the case to rewrite its output");
  return poly;
}

/// The index of the entry of `series` nearest in time to t, or -1 when series is empty.
long nearest(const std::vector<PvdEntry>& series, double t) {
  long best = -1;
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double g = std::abs(series[i].time_s - t);
    if (g < gap) {
      gap = g;
      best = static_cast<long>(i);
    }
  }
  return best;
}

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void add(const double b[6]) {
    if (!(b[0] <= b[1])) return;  // empty data set
    x0 = std::min(x0, b[0]);
    x1 = std::max(x1, b[1]);
    y0 = std::min(y0, b[2]);
    y1 = std::max(y1, b[3]);
  }
  bool empty() const { return !(x0 <= x1); }
};

/// Runs `argv` (argv[0] a full path) with stdin from /dev/null and waits for it; returns its exit
/// status, or -1 when it did not exit normally. Throws SubprocessError when it cannot be started.
int run_program(const std::vector<std::string>& argv) {
  SpawnOptions io;
  io.in = Redirect::null();
  return spawn(argv, io).wait().exit_code;
}

/// A "nice" scale-bar length (1, 2 or 5 x 10^k m) of at most `max_len` m.
double nice_length(double max_len) {
  const double decade = std::pow(10.0, std::floor(std::log10(max_len)));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * decade <= max_len) return m * decade;
  return decade;
}

std::string length_label(double len_m) {
  if (len_m >= 1.0) return fmt::format("{:g} m", len_m);
  if (len_m >= 1e-3) return fmt::format("{:g} mm", len_m * 1e3);
  return fmt::format("{:g} um", len_m * 1e6);
}

fs::path frame_path(const fs::path& dir, std::size_t k) {
  return dir / fmt::format("frame_{:05d}.png", k);
}

}  // namespace

RenderResult render_run(const RenderOptions& opt) {
  const fs::path& run = opt.run_dir;
  std::error_code ec;
  if (!fs::is_directory(run, ec))
    throw InputError(
        {run.string(), 0}, "",
        fs::exists(run, ec) ? fmt::format("'{}' is a file, not a run folder", run.string())
                            : fmt::format("the run folder '{}' does not exist", run.string()),
        "Give the --out folder of a run: gannet run --out DIR, then gannet render DIR");
  const fs::path pvd = run / "fluid.pvd";
  if (!fs::is_regular_file(pvd, ec))
    throw InputError(
        {pvd.string(), 0}, "", fmt::format("'{}' has no fluid.pvd", run.string()),
        "Render the --out folder of a run that wrote VTK output (output.vtk_interval > 0)");
  const std::vector<PvdEntry> fluid = read_pvd(pvd);
  if (fluid.empty())
    throw InputError({pvd.string(), 0}, "", "fluid.pvd lists no DataSet",
                     "Let the run write at least one frame, then render again");
  for (const auto& e : fluid)
    if (!fs::is_regular_file(e.file, ec))
      throw InputError({pvd.string(), 0}, "",
                       fmt::format("fluid.pvd lists '{}', which does not exist", e.file.string()),
                       "Re-run the case into this folder to rewrite its output");
  std::vector<PvdEntry> targets;
  if (fs::is_regular_file(run / "targets.pvd", ec)) {
    for (auto& e : read_pvd(run / "targets.pvd"))
      if (fs::is_regular_file(e.file, ec)) targets.push_back(e);
  }
  const std::string case_name = read_case_name(
      run / "case.resolved.toml", fs::absolute(run).lexically_normal().filename().string());
  const std::size_t every = std::max<std::size_t>(opt.every, 1);

  // Pass 1: the bounds over all frames (fluid and targets) and the colour range.
  Box box;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& e : fluid) {
    const auto grid = read_fluid(e.file, opt.field);
    if (grid->GetNumberOfPoints() == 0) continue;
    double b[6];
    grid->GetBounds(b);
    box.add(b);
    double r[2];
    grid->GetPointData()->GetArray(kScalarName)->GetRange(r);
    if (std::isfinite(r[0])) lo = std::min(lo, r[0]);
    if (std::isfinite(r[1])) hi = std::max(hi, r[1]);
  }
  for (const auto& e : targets) {
    double b[6];
    read_targets(e.file)->GetBounds(b);
    box.add(b);
  }
  if (box.empty())
    throw InputError({pvd.string(), 0}, "", "every frame of fluid.pvd is empty",
                     "Render a run whose fluid has nodes");
  if (!(lo <= hi)) lo = hi = 0.0;
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {  // a flat field: give the bar a span
    const double pad =
        opt.field == RenderField::kFragment ? 0.5 : std::max(1.0, std::abs(hi) * 0.05);
    lo -= pad;
    hi += pad;
  }

  // The world-to-pixel map: the union box fitted into the plot area, aspect kept.
  const int W = opt.width, H = opt.height;
  const double left = 60, right = 250, top = 90, bottom = 100;  // px kept for text and the bars
  const double plot_w = W - left - right, plot_h = H - top - bottom;
  const double dx = std::max(box.x1 - box.x0, 1e-9), dy = std::max(box.y1 - box.y0, 1e-9);
  const double scale = std::min(plot_w / dx, plot_h / dy);  // px per m
  const double cx = 0.5 * (box.x0 + box.x1), cy = 0.5 * (box.y0 + box.y1);
  const double origin_col = left + 0.5 * plot_w - scale * cx;
  const double origin_row = top + 0.5 * plot_h + scale * cy;  // rows counted from the top

  const fs::path out_dir = run / "render";
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError({out_dir.string(), 0}, "", "cannot create the render folder",
                     "Render a run folder that you can write");
  write_file_atomically(
      out_dir / "view.json",
      fmt::format("{{\n  \"width\": {},\n  \"height\": {},\n  \"scale_px_per_m\": {:.17g},\n"
                  "  \"origin_px\": [{:.17g}, {:.17g}],\n"
                  "  \"mapping\": \"column = origin_px[0] + scale * x; row from top = origin_px[1] "
                  "- scale * y\",\n"
                  "  \"field\": \"{}\",\n  \"range\": [{:.17g}, {:.17g}]\n}}\n",
                  W, H, scale, origin_col, origin_row, field_array(opt.field), lo, hi));

  // The scene, built once; each frame swaps the data in.
  const ScopedDisplay display;  // before any window: VTK aborts without an X server
  vtkNew<vtkLookupTable> lut;
  lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  lut->SetSaturationRange(1.0, 1.0);
  lut->SetValueRange(0.9, 0.9);
  lut->SetNumberOfTableValues(
      opt.field == RenderField::kFragment
          ? std::clamp<int>(static_cast<int>(std::lround(hi - lo)) + 1, 2, 256)
          : 256);
  lut->SetTableRange(lo, hi);
  lut->Build();

  vtkNew<vtkDataSetMapper> fluid_mapper;
  fluid_mapper->SetLookupTable(lut);
  fluid_mapper->SetScalarModeToUsePointFieldData();
  fluid_mapper->SelectColorArray(kScalarName);
  fluid_mapper->SetScalarRange(lo, hi);
  fluid_mapper->UseLookupTableScalarRangeOff();
  fluid_mapper->ScalarVisibilityOn();
  fluid_mapper->SetInterpolateScalarsBeforeMapping(opt.field != RenderField::kFragment);
  vtkNew<vtkActor> fluid_actor;
  fluid_actor->SetMapper(fluid_mapper);
  fluid_actor->GetProperty()->LightingOff();
  fluid_actor->GetProperty()->SetAmbient(1.0);
  fluid_actor->GetProperty()->SetDiffuse(0.0);

  vtkNew<vtkPolyDataMapper> target_mapper;
  target_mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> target_actor;
  target_actor->SetMapper(target_mapper);
  target_actor->GetProperty()->SetColor(0.12, 0.12, 0.12);
  target_actor->GetProperty()->SetLineWidth(3.0);
  target_actor->GetProperty()->LightingOff();
  target_actor->SetPosition(0.0, 0.0, 1e-3 * std::max(dx, dy));  // in front of the fluid

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->AddActor(fluid_actor);
  renderer->AddActor(target_actor);

  auto text = [&](int size, bool bold) {
    vtkNew<vtkTextActor> t;
    t->GetTextProperty()->SetColor(0.0, 0.0, 0.0);
    t->GetTextProperty()->SetFontSize(size);
    t->GetTextProperty()->SetBold(bold);
    t->GetTextProperty()->SetFontFamilyToArial();
    renderer->AddViewProp(t);
    return vtkSmartPointer<vtkTextActor>(t.GetPointer());
  };
  const auto title = text(26, true);
  title->SetInput(case_name.c_str());
  title->SetDisplayPosition(static_cast<int>(left), H - 42);
  const auto clock = text(22, false);
  clock->SetDisplayPosition(static_cast<int>(left), H - 74);

  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(lut);
  bar->SetTitle(field_title(opt.field).c_str());
  bar->SetNumberOfLabels(opt.field == RenderField::kFragment
                             ? std::clamp<int>(static_cast<int>(std::lround(hi - lo)) + 1, 2, 6)
                             : 6);
  bar->SetLabelFormat(opt.field == RenderField::kFragment ? "%.0f" : "%-#.4g");
  bar->UnconstrainedFontSizeOn();
  bar->GetTitleTextProperty()->SetColor(0.0, 0.0, 0.0);
  bar->GetTitleTextProperty()->SetFontSize(20);
  bar->GetTitleTextProperty()->SetBold(true);
  bar->GetTitleTextProperty()->SetItalic(false);
  bar->GetTitleTextProperty()->ShadowOff();
  bar->GetLabelTextProperty()->SetColor(0.0, 0.0, 0.0);
  bar->GetLabelTextProperty()->SetFontSize(18);
  bar->GetLabelTextProperty()->SetItalic(false);
  bar->GetLabelTextProperty()->ShadowOff();
  bar->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
  bar->GetPositionCoordinate()->SetValue(W - right + 30, bottom);
  bar->GetPosition2Coordinate()->SetCoordinateSystemToDisplay();
  bar->GetPosition2Coordinate()->SetValue(right - 50, H - top - bottom);
  bar->SetMaximumWidthInPixels(static_cast<int>(right - 50));
  bar->SetBarRatio(0.25);
  bar->SetVerticalTitleSeparation(16);
  renderer->AddViewProp(bar);

  // The scale bar, in display coordinates (pixels from the bottom left).
  const double bar_len = nice_length(0.3 * plot_w / scale);
  const double bar_px = bar_len * scale, bx = left, by = 40, tick = 8;
  vtkNew<vtkPoints> sp;
  sp->InsertNextPoint(bx, by, 0);
  sp->InsertNextPoint(bx + bar_px, by, 0);
  sp->InsertNextPoint(bx, by - tick, 0);
  sp->InsertNextPoint(bx, by + tick, 0);
  sp->InsertNextPoint(bx + bar_px, by - tick, 0);
  sp->InsertNextPoint(bx + bar_px, by + tick, 0);
  vtkNew<vtkCellArray> sl;
  for (vtkIdType i = 0; i < 6; i += 2) {
    const vtkIdType ids[2] = {i, i + 1};
    sl->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> scale_poly;
  scale_poly->SetPoints(sp);
  scale_poly->SetLines(sl);
  vtkNew<vtkPolyDataMapper2D> scale_mapper;
  scale_mapper->SetInputData(scale_poly);
  vtkNew<vtkActor2D> scale_actor;
  scale_actor->SetMapper(scale_mapper);
  scale_actor->GetProperty()->SetColor(0.0, 0.0, 0.0);
  scale_actor->GetProperty()->SetLineWidth(3.0);
  renderer->AddViewProp(scale_actor);
  const auto scale_text = text(20, false);
  scale_text->SetInput(length_label(bar_len).c_str());
  scale_text->SetDisplayPosition(static_cast<int>(bx + bar_px + 14), static_cast<int>(by - 9));

  vtkCamera* cam = renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double focal_x = (0.5 * W - origin_col) / scale, focal_y = (origin_row - 0.5 * H) / scale;
  const double dist = 10.0 * std::max(dx, dy);
  cam->SetFocalPoint(focal_x, focal_y, 0.0);
  cam->SetPosition(focal_x, focal_y, dist);
  cam->SetViewUp(0.0, 1.0, 0.0);
  cam->SetParallelScale(0.5 * H / scale);
  cam->SetClippingRange(0.5 * dist, 1.5 * dist);

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(W, H);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);

  RenderResult result;
  for (std::size_t i = 0; i < fluid.size(); i += every) {
    const auto grid = read_fluid(fluid[i].file, opt.field);
    fluid_mapper->SetInputData(grid);
    const long ti = nearest(targets, fluid[i].time_s);
    if (ti >= 0) {
      target_mapper->SetInputData(read_targets(targets[static_cast<std::size_t>(ti)].file));
      target_actor->VisibilityOn();
    } else {
      target_actor->VisibilityOff();
    }
    clock->SetInput(fmt::format("t = {:.3f} ms", fluid[i].time_s * 1e3).c_str());
    window->Render();

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    const fs::path png = frame_path(out_dir, result.frames);
    write_atomically_with(png, [&](const fs::path& tmp) {
      vtkNew<vtkPNGWriter> writer;
      writer->SetFileName(tmp.c_str());
      writer->SetInputConnection(grab->GetOutputPort());
      writer->Write();
      if (writer->GetErrorCode() != 0 || !fs::is_regular_file(tmp))
        throw std::runtime_error(fmt::format("cannot write '{}'", png.string()));
    });
    ++result.frames;
  }
  // Frames of an earlier, longer render would join the animation: remove them.
  for (std::size_t k = result.frames; fs::exists(frame_path(out_dir, k), ec); ++k)
    fs::remove(frame_path(out_dir, k), ec);

  if (!opt.animate) return result;
  if (const std::string ffmpeg = find_on_path("ffmpeg"); !ffmpeg.empty()) {
    const fs::path mp4 = out_dir / "animation.mp4";
    try {
      write_atomically_with(mp4, [&](const fs::path& tmp) {
        const int rc = run_program({ffmpeg,
                                    "-y",
                                    "-loglevel",
                                    "error",
                                    "-nostdin",
                                    "-framerate",
                                    "25",
                                    "-i",
                                    (out_dir / "frame_%05d.png").string(),
                                    "-frames:v",
                                    std::to_string(result.frames),
                                    "-c:v",
                                    "libx264",
                                    "-pix_fmt",
                                    "yuv420p",
                                    "-r",
                                    "25",
                                    "-f",
                                    "mp4",
                                    tmp.string()});
        if (rc != 0) throw std::runtime_error(fmt::format("ffmpeg exited with status {}", rc));
      });
      result.animation = mp4;
    } catch (const std::exception& e) {
      std::cerr << fmt::format("gannet: warning: no animation.mp4: {}; the frames are in {}\n",
                               e.what(), out_dir.string());
    }
  } else if (const std::string convert = find_on_path("convert"); !convert.empty()) {
    const fs::path gif = out_dir / "animation.gif";
    try {
      write_atomically_with(gif, [&](const fs::path& tmp) {
        std::vector<std::string> args{convert, "-delay", "4", "-loop", "0"};
        for (std::size_t k = 0; k < result.frames; ++k)
          args.push_back(frame_path(out_dir, k).string());
        args.push_back("gif:" + tmp.string());
        const int rc = run_program(args);
        if (rc != 0 || !fs::is_regular_file(tmp))
          throw std::runtime_error(fmt::format("convert exited with status {}", rc));
      });
      result.animation = gif;
      std::cerr << "gannet: ffmpeg is not installed, so the animation is a GIF; for an MP4: "
                   "apt-get install ffmpeg\n";
    } catch (const std::exception& e) {
      std::cerr << fmt::format(
          "gannet: warning: no animation: {}. For an MP4, install ffmpeg: apt-get install ffmpeg\n",
          e.what());
    }
  } else {
    std::cerr
        << "gannet: no animation written: neither ffmpeg nor ImageMagick's convert is on PATH. "
           "Install it with: apt-get install ffmpeg\n";
  }
  return result;
}

}  // namespace gannet::postproc
