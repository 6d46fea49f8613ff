// render_run (render.hpp): PNG frames of a run with VTK, off screen under an X display, and an
// animation of them with ffmpeg or ImageMagick.

#include "postproc/render.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorSeries.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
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
#include <vtkVariant.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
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

/// A fluid file read back, with what the renderer needs of it.
struct FluidData {
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  std::vector<char> particle;  ///< per node: a fluid particle (not a wall node)
  std::vector<int> fragment;   ///< per node: its stable fragment id, -1 for none
  std::vector<double> value;   ///< per node: p (Pa) or |u| (m/s); empty for fragments
};

FluidData read_fluid(const fs::path& file, RenderField field) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  FluidData d;
  d.grid = reader->GetOutput();
  const std::string fix = "Re-run the case to rewrite its output, or pick another run folder";
  if (d.grid == nullptr)
    throw InputError({file.string(), 0}, "", "cannot read the fluid file", fix);
  const vtkIdType n = d.grid->GetNumberOfPoints();
  if (n == 0) return d;
  vtkPointData* pd = d.grid->GetPointData();
  vtkDataArray* fragment = pd->GetArray("fragment");
  vtkDataArray* id = pd->GetArray("id");  // absent from files older than the particle ids
  vtkDataArray* a = field == RenderField::kFragment ? fragment : pd->GetArray(field_array(field));
  if (a == nullptr || fragment == nullptr)
    throw InputError(
        {file.string(), 0}, "",
        fmt::format("the fluid file has no point array '{}'", a ? "fragment" : field_array(field)),
        fix);
  d.particle.resize(static_cast<std::size_t>(n));
  d.fragment.resize(static_cast<std::size_t>(n));
  if (field != RenderField::kFragment) d.value.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.fragment[k] = static_cast<int>(fragment->GetTuple1(i));
    d.particle[k] = id ? id->GetTuple1(i) >= 0.0 : d.fragment[k] >= 0;
    if (field == RenderField::kPressure) d.value[k] = a->GetComponent(i, 0);
    if (field == RenderField::kVelocity) {
      double m2 = 0.0;
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
        m2 += a->GetComponent(i, c) * a->GetComponent(i, c);
      d.value[k] = std::sqrt(m2);
    }
  }
  return d;
}

/// The q-quantile (q in [0, 1]) of `v` (reordered), or 0 when v is empty.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// The smallest of 1, 2, 2.5 and 5 x 10^k that is at least x (> 0): a tick step.
double nice_step(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 2.5, 5.0})
    if (m * decade >= x * (1.0 - 1e-9)) return m * decade;
  return 10.0 * decade;
}

/// The colour range and its ticks, in the unit shown (Pa, kPa, MPa or m/s).
struct Scale {
  double lo = 0.0, hi = 1.0;   ///< the range, SI (Pa or m/s)
  double unit = 1.0;           ///< SI per shown unit (1e6 for MPa)
  std::string title;           ///< "pressure [MPa]"
  std::vector<double> ticks;   ///< in the shown unit
};

Scale make_scale(RenderField field, std::optional<std::array<double, 2>> range, double robust) {
  Scale s;
  double step = 0.0;
  if (range) {
    s.lo = (*range)[0], s.hi = (*range)[1];
    step = nice_step((s.hi - s.lo) / 5.0);
  } else if (field == RenderField::kPressure) {
    // +-P: about three round steps either side of 0, P a whole number of them.
    robust = robust > 0.0 ? robust : 1.0;
    step = nice_step(robust / 3.0);
    s.hi = step * std::ceil(robust / step * (1.0 - 1e-9));
    s.lo = -s.hi;
  } else {
    robust = robust > 0.0 ? robust : 1.0;
    step = nice_step(robust / 4.0);
    s.lo = 0.0, s.hi = step * std::ceil(robust / step * (1.0 - 1e-9));
  }
  const double big = std::max(std::abs(s.lo), std::abs(s.hi));
  if (field == RenderField::kPressure) {
    s.unit = big >= 1e6 ? 1e6 : big >= 1e3 ? 1e3 : 1.0;
    s.title = fmt::format("pressure [{}]", s.unit == 1e6 ? "MPa" : s.unit == 1e3 ? "kPa" : "Pa");
  } else {
    s.title = "speed [m/s]";
  }
  for (double t = step * std::ceil(s.lo / step - 1e-9); t <= s.hi + 1e-9 * step; t += step)
    s.ticks.push_back((std::abs(t) < 1e-9 * step ? 0.0 : t) / s.unit);
  return s;
}

/// A lookup table of 256 colours over [lo, hi] from VTK's colour functions: pressure on the
/// diverging cool-warm map (Moreland 2009; ParaView's "Cool to Warm" end points, interpolated
/// by vtkColorTransferFunction's diverging colour space) with its neutral grey at 0; speed on
/// ColorBrewer's sequential blue-purple (vtkColorSeries), interpolated in CIE Lab, without its
/// near-white first class, which would vanish on the white background.
vtkSmartPointer<vtkLookupTable> continuous_table(RenderField field, double lo, double hi) {
  vtkNew<vtkColorTransferFunction> ctf;
  if (field == RenderField::kPressure) {
    ctf->SetColorSpaceToDiverging();
    const double cool[3] = {0.230, 0.299, 0.754}, warm[3] = {0.706, 0.016, 0.150};
    if (lo < 0.0 && hi > 0.0) {
      const double m = std::max(-lo, hi);  // the same colour for the same |p| on both sides
      ctf->AddRGBPoint(-m, cool[0], cool[1], cool[2]);
      ctf->AddRGBPoint(m, warm[0], warm[1], warm[2]);
    } else {
      ctf->AddRGBPoint(lo, cool[0], cool[1], cool[2]);
      ctf->AddRGBPoint(hi, warm[0], warm[1], warm[2]);
    }
  } else {
    vtkNew<vtkColorSeries> series;
    series->SetColorScheme(vtkColorSeries::BREWER_SEQUENTIAL_BLUE_PURPLE_9);
    ctf->SetColorSpaceToLab();
    const int first = 1, last = series->GetNumberOfColors() - 1;
    for (int k = first; k <= last; ++k) {
      const vtkColor3ub c = series->GetColor(k);
      ctf->AddRGBPoint(lo + (hi - lo) * (k - first) / double(last - first), c.GetRed() / 255.0,
                       c.GetGreen() / 255.0, c.GetBlue() / 255.0);
    }
  }
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetTableRange(lo, hi);
  for (int k = 0; k < 256; ++k) {
    double rgb[3];
    ctf->GetColor(lo + (hi - lo) * k / 255.0, rgb);
    lut->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
  }
  return lut;
}

/// Fragments with at least this many particles in some frame get a colour of their own (a
/// body, as the volume bookkeeping counts one: docs/design.md); smaller ones are grey.
constexpr int kBodyParticles = 30;

/// A categorical table: one ColorBrewer "Dark2" colour (vtkColorSeries) per stable id of
/// `bodies`, in id order, the same in every frame; every other id maps to the NaN colour, grey.
vtkSmartPointer<vtkLookupTable> fragment_table(const std::vector<int>& bodies) {
  vtkNew<vtkColorSeries> series;
  series->SetColorScheme(vtkColorSeries::BREWER_QUALITATIVE_DARK2);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->IndexedLookupOn();
  lut->SetNumberOfTableValues(std::max<vtkIdType>(1, static_cast<vtkIdType>(bodies.size())));
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const vtkColor3ub c = series->GetColor(static_cast<int>(k) % series->GetNumberOfColors());
    lut->SetTableValue(static_cast<vtkIdType>(k), c.GetRed() / 255.0, c.GetGreen() / 255.0,
                       c.GetBlue() / 255.0, 1.0);
    lut->SetAnnotation(vtkVariant(bodies[k]), std::to_string(bodies[k]));
  }
  lut->SetNanColor(0.62, 0.62, 0.62, 1.0);
  return lut;
}

/// The fluid's triangles' outline: the edges that belong to one triangle only.
vtkSmartPointer<vtkPolyData> boundary_edges(vtkUnstructuredGrid* grid) {
  std::map<std::pair<vtkIdType, vtkIdType>, int> uses;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    grid->GetCellPoints(c, ids);
    const vtkIdType m = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k < m; ++k) {
      const vtkIdType a = ids->GetId(k), b = ids->GetId((k + 1) % m);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  vtkNew<vtkCellArray> lines;
  for (const auto& [edge, count] : uses)
    if (count == 1) {
      const vtkIdType e[2] = {edge.first, edge.second};
      lines->InsertNextCell(2, e);
    }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(grid->GetPoints());
  poly->SetLines(lines);
  return poly;
}

/// The grid with its colouring: point scalars in the shown unit, or for fragments, cell scalars
/// (a triangle's fragment is that of its fluid nodes), so that no colour blends across a wall.
void set_colouring(const FluidData& d, RenderField field, double unit) {
  if (field == RenderField::kFragment) {
    vtkNew<vtkIntArray> s;
    s->SetName(kScalarName);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < d.grid->GetNumberOfCells(); ++c) {
      d.grid->GetCellPoints(c, ids);
      int f = -1;
      for (vtkIdType k = 0; k < ids->GetNumberOfIds() && f < 0; ++k)
        f = d.fragment[static_cast<std::size_t>(ids->GetId(k))];
      s->InsertNextValue(f);
    }
    d.grid->GetCellData()->AddArray(s);
    return;
  }
  vtkNew<vtkDoubleArray> s;
  s->SetName(kScalarName);
  s->SetNumberOfTuples(static_cast<vtkIdType>(d.value.size()));
  for (std::size_t k = 0; k < d.value.size(); ++k)
    s->SetValue(static_cast<vtkIdType>(k), d.value[k] / unit);
  d.grid->GetPointData()->AddArray(s);
}
vtkSmartPointer<vtkPolyData> read_targets(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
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
        {run.string(), 0}, "", fmt::format("the run folder '{}' does not exist", run.string()),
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
  if (opt.range && !((*opt.range)[0] < (*opt.range)[1]))
    throw InputError({"--range", 0}, "",
                     fmt::format("the range [{:g}, {:g}] is empty", (*opt.range)[0],
                                 (*opt.range)[1]),
                     "Give LO,HI with LO < HI, in Pa for pressure and m/s for velocity");
  std::vector<PvdEntry> targets;
  if (fs::is_regular_file(run / "targets.pvd", ec)) {
    for (auto& e : read_pvd(run / "targets.pvd"))
      if (fs::is_regular_file(e.file, ec)) targets.push_back(e);
  }
  const std::string case_name = read_case_name(
      run / "case.resolved.toml", fs::absolute(run).lexically_normal().filename().string());
  const std::size_t every = std::max<std::size_t>(opt.every, 1);

  // Pass 1, over the frames to render: where the fluid's particles are, the field's magnitudes
  // for the robust range, and each fragment's largest particle count.
  std::vector<double> xs, ys, magnitudes;
  std::map<int, int> largest;  // stable id -> its most particles in a frame
  for (std::size_t i = 0; i < fluid.size(); i += every) {
    const FluidData d = read_fluid(fluid[i].file, opt.field);
    std::map<int, int> count;
    for (vtkIdType k = 0; k < d.grid->GetNumberOfPoints(); ++k) {
      const auto j = static_cast<std::size_t>(k);
      if (!d.particle[j]) continue;
      double x[3];
      d.grid->GetPoint(k, x);
      xs.push_back(x[0]), ys.push_back(x[1]);
      if (!d.value.empty() && std::isfinite(d.value[j])) magnitudes.push_back(std::abs(d.value[j]));
      if (d.fragment[j] >= 0) ++count[d.fragment[j]];
    }
    for (const auto& [id, n] : count) largest[id] = std::max(largest[id], n);
  }
  if (xs.empty())
    throw InputError({pvd.string(), 0}, "", "every frame of fluid.pvd is empty",
                     "Render a run whose fluid has particles");
  const Scale scale_bar = make_scale(opt.field, opt.range, quantile(magnitudes, 0.99));
  std::vector<int> bodies;
  for (const auto& [id, n] : largest)
    if (n >= kBodyParticles) bodies.push_back(id);

  // The view: where the fluid is over the frames, stray drops left out, and a margin.
  double x0 = quantile(xs, 0.002), x1 = quantile(xs, 0.998);
  double y0 = quantile(ys, 0.002), y1 = quantile(ys, 0.998);
  const double margin = 0.08 * std::max({x1 - x0, y1 - y0, 1e-6});
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const int H = std::max(240, opt.height / 2 * 2);
  const double left = 40, right = opt.field == RenderField::kFragment ? 200 : 190, top = 86,
               bottom = 74;  // px kept for the text, the colour bar or legend, the scale bar
  const double plot_h = H - top - bottom;
  const double dx = x1 - x0, dy = y1 - y0;
  const int W = opt.width > 0 ? std::max(2, opt.width / 2 * 2)
                              : 2 * static_cast<int>(std::lround(std::clamp(
                                        0.5 * (left + right + plot_h * dx / dy), 320.0, 800.0)));
  const double plot_w = W - left - right;
  const double scale = std::min(plot_w / dx, plot_h / dy);  // px per m
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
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
                  "  \"field\": \"{}\",\n  \"range\": [{:.17g}, {:.17g}],\n"
                  "  \"fragments_coloured\": [{}]\n}}\n",
                  W, H, scale, origin_col, origin_row, field_array(opt.field), scale_bar.lo,
                  scale_bar.hi, fmt::join(bodies, ", ")));

  // The scene, built once; each frame swaps the data in.
  const ScopedDisplay display;  // before any window: VTK aborts without an X server
  const bool categorical = opt.field == RenderField::kFragment;
  const vtkSmartPointer<vtkLookupTable> lut =
      categorical ? fragment_table(bodies)
                  : continuous_table(opt.field, scale_bar.lo / scale_bar.unit,
                                     scale_bar.hi / scale_bar.unit);

  vtkNew<vtkDataSetMapper> fluid_mapper;
  fluid_mapper->SetLookupTable(lut);
  if (categorical) {
    fluid_mapper->SetScalarModeToUseCellFieldData();
  } else {
    fluid_mapper->SetScalarModeToUsePointFieldData();
    fluid_mapper->SetScalarRange(scale_bar.lo / scale_bar.unit, scale_bar.hi / scale_bar.unit);
    fluid_mapper->SetInterpolateScalarsBeforeMapping(true);
  }
  fluid_mapper->SelectColorArray(kScalarName);
  fluid_mapper->UseLookupTableScalarRangeOn();
  fluid_mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> fluid_actor;
  fluid_actor->SetMapper(fluid_mapper);
  fluid_actor->GetProperty()->LightingOff();
  fluid_actor->GetProperty()->SetAmbient(1.0);
  fluid_actor->GetProperty()->SetDiffuse(0.0);

  const double depth = 1e-3 * std::max(dx, dy);  // what is drawn in front of the fluid
  vtkNew<vtkPolyDataMapper> outline_mapper;
  outline_mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> outline_actor;
  outline_actor->SetMapper(outline_mapper);
  outline_actor->GetProperty()->SetColor(0.25, 0.25, 0.25);
  outline_actor->GetProperty()->SetLineWidth(1.0);
  outline_actor->GetProperty()->LightingOff();
  outline_actor->SetPosition(0.0, 0.0, 0.5 * depth);

  vtkNew<vtkPolyDataMapper> target_mapper;
  target_mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> target_actor;
  target_actor->SetMapper(target_mapper);
  target_actor->GetProperty()->SetColor(0.1, 0.1, 0.1);
  target_actor->GetProperty()->SetLineWidth(3.0);
  target_actor->GetProperty()->LightingOff();
  target_actor->SetPosition(0.0, 0.0, depth);

  // The same outline's nodes as round dots of the line's width, which close the notches VTK's
  // wide lines leave where two segments meet at an angle.
  vtkNew<vtkActor> target_joints;
  target_joints->SetMapper(target_mapper);
  target_joints->GetProperty()->SetColor(0.1, 0.1, 0.1);
  target_joints->GetProperty()->SetRepresentationToPoints();
  target_joints->GetProperty()->SetPointSize(3.0);
  target_joints->GetProperty()->RenderPointsAsSpheresOn();
  target_joints->GetProperty()->LightingOff();
  target_joints->SetPosition(0.0, 0.0, depth);

  // Two layers: the scene in the plot area only, so that a long target ends at its edge, and
  // the annotations (title, time, colour bar or legend, scale bar) around it.
  vtkNew<vtkRenderer> scene;
  scene->SetLayer(1);
  scene->SetViewport(left / W, bottom / H, (W - right) / W, (H - top) / H);
  scene->UseFXAAOn();  // anti-aliased edges: the offscreen window has no multisampling
  scene->AddActor(fluid_actor);
  scene->AddActor(outline_actor);
  scene->AddActor(target_actor);
  scene->AddActor(target_joints);
  vtkNew<vtkRenderer> renderer;
  renderer->SetLayer(0);
  renderer->SetBackground(1.0, 1.0, 1.0);

  auto text = [&](int size, bool bold) {
    vtkNew<vtkTextActor> t;
    t->GetTextProperty()->SetColor(0.0, 0.0, 0.0);
    t->GetTextProperty()->SetFontSize(size);
    t->GetTextProperty()->SetBold(bold);
    t->GetTextProperty()->SetFontFamilyToArial();
    renderer->AddViewProp(t);
    return vtkSmartPointer<vtkTextActor>(t.GetPointer());
  };
  const auto title = text(24, true);
  title->SetInput(case_name.c_str());
  title->SetDisplayPosition(static_cast<int>(left), H - 38);
  const auto clock = text(22, false);
  clock->SetDisplayPosition(static_cast<int>(left), H - 70);

  if (categorical) {
    // A legend of swatches: one per coloured fragment, and the grey of the small ones.
    const auto heading = text(20, true);
    heading->SetInput("fragment (id)");
    heading->SetDisplayPosition(static_cast<int>(W - right + 16), static_cast<int>(H - top + 6));
    std::vector<std::pair<std::string, std::array<double, 3>>> entries;
    for (const int id : bodies) {
      std::array<double, 3> rgb{};
      lut->GetColor(id, rgb.data());
      entries.emplace_back(std::to_string(id), rgb);
    }
    const double* nan = lut->GetNanColor();  // RGBA
    entries.emplace_back(fmt::format("< {} particles", kBodyParticles),
                         std::array<double, 3>{nan[0], nan[1], nan[2]});
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const double x = W - right + 18, y = H - top - 28.0 * static_cast<double>(k + 1), side = 18;
      vtkNew<vtkPoints> corners;
      for (const auto& [u, v] : {std::pair{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}})
        corners->InsertNextPoint(x + u, y + v, 0.0);
      vtkNew<vtkCellArray> quad;
      const vtkIdType q[4] = {0, 1, 2, 3};
      quad->InsertNextCell(4, q);
      vtkNew<vtkPolyData> square;
      square->SetPoints(corners);
      square->SetPolys(quad);
      vtkNew<vtkPolyDataMapper2D> square_mapper;
      square_mapper->SetInputData(square);
      vtkNew<vtkActor2D> swatch;
      swatch->SetMapper(square_mapper);
      swatch->GetProperty()->SetColor(entries[k].second.data());
      renderer->AddViewProp(swatch);
      const auto label = text(18, false);
      label->SetInput(entries[k].first.c_str());
      label->SetDisplayPosition(static_cast<int>(x + side + 10), static_cast<int>(y));
    }
  } else {
    vtkNew<vtkScalarBarActor> bar;
    bar->SetLookupTable(lut);
    bar->SetTitle(scale_bar.title.c_str());
    bar->UnconstrainedFontSizeOn();
    bar->GetTitleTextProperty()->SetColor(0.0, 0.0, 0.0);
    bar->GetTitleTextProperty()->SetFontSize(20);
    bar->GetTitleTextProperty()->SetBold(true);
    bar->GetTitleTextProperty()->SetItalic(false);
    bar->GetTitleTextProperty()->ShadowOff();
    bar->GetLabelTextProperty()->SetColor(0.0, 0.0, 0.0);
    bar->GetLabelTextProperty()->SetFontSize(18);
    bar->GetLabelTextProperty()->SetItalic(false);
    bar->GetLabelTextProperty()->SetBold(false);
    bar->GetLabelTextProperty()->ShadowOff();
    vtkNew<vtkDoubleArray> ticks;
    for (const double t : scale_bar.ticks) ticks->InsertNextValue(t);
    bar->SetUseCustomLabels(true);
    bar->SetCustomLabels(ticks);
    bar->SetLabelFormat("%g");
    bar->SetDrawAnnotations(false);
    bar->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
    bar->GetPositionCoordinate()->SetValue(W - right + 30, bottom);
    bar->GetPosition2Coordinate()->SetCoordinateSystemToDisplay();
    bar->GetPosition2Coordinate()->SetValue(right - 50, H - top - bottom);
    bar->SetMaximumWidthInPixels(static_cast<int>(right - 50));
    bar->SetBarRatio(0.22);
    bar->SetVerticalTitleSeparation(14);
    renderer->AddViewProp(bar);
  }

  // The scale bar, in display coordinates (pixels from the bottom left).
  const double bar_len = nice_length(0.3 * plot_w / scale);
  const double bar_px = bar_len * scale, bx = left, by = 32, tick = 8;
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

  vtkCamera* cam = scene->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double dist = 10.0 * std::max(dx, dy);
  cam->SetFocalPoint(cx, cy, 0.0);
  cam->SetPosition(cx, cy, dist);
  cam->SetViewUp(0.0, 1.0, 0.0);
  cam->SetParallelScale(0.5 * plot_h / scale);
  cam->SetClippingRange(0.5 * dist, 1.5 * dist);

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(W, H);
  window->SetMultiSamples(0);
  window->SetNumberOfLayers(2);
  window->AddRenderer(renderer);
  window->AddRenderer(scene);

  // The time's decimals: one more than the frames' spacing in ms needs (0.1 ms: "2.70 ms").
  double spacing_ms = std::numeric_limits<double>::infinity();
  for (std::size_t i = every; i < fluid.size(); i += every)
    if (fluid[i].time_s > fluid[i - every].time_s)
      spacing_ms = std::min(spacing_ms, 1e3 * (fluid[i].time_s - fluid[i - every].time_s));
  const int decimals =
      std::isfinite(spacing_ms)
          ? std::clamp(static_cast<int>(std::ceil(-std::log10(spacing_ms) - 1e-9)) + 1, 0, 4)
          : 2;

  RenderResult result;
  for (std::size_t i = 0; i < fluid.size(); i += every) {
    const FluidData d = read_fluid(fluid[i].file, opt.field);
    set_colouring(d, opt.field, scale_bar.unit);
    fluid_mapper->SetInputData(d.grid);
    outline_mapper->SetInputData(boundary_edges(d.grid));
    const long ti = nearest(targets, fluid[i].time_s);
    if (ti >= 0) {
      target_mapper->SetInputData(read_targets(targets[static_cast<std::size_t>(ti)].file));
      target_actor->VisibilityOn();
      target_joints->VisibilityOn();
    } else {
      target_actor->VisibilityOff();
      target_joints->VisibilityOff();
    }
    clock->SetInput(fmt::format("t = {:.{}f} ms", fluid[i].time_s * 1e3, decimals).c_str());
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
                                    "-movflags",
                                    "+faststart",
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
