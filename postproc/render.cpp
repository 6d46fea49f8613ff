// render_run (render.hpp): PNG frames of a run with VTK, off screen under an X display, and an
// animation of them with ffmpeg or ImageMagick. What it reads of the run is in render_input.cpp.

#include "postproc/render.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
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
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "postproc/animation.hpp"
#include "postproc/colour_map.hpp"
#include "postproc/render_input.hpp"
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

/// A lookup table of 256 colours over [lo, hi] (continuous_colours).
vtkSmartPointer<vtkLookupTable> continuous_table(RenderField field, double lo, double hi) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const std::vector<Rgb> colours = continuous_colours(field, lo, hi, 256);
  lut->SetNumberOfTableValues(static_cast<vtkIdType>(colours.size()));
  lut->SetTableRange(lo, hi);
  for (std::size_t k = 0; k < colours.size(); ++k)
    lut->SetTableValue(static_cast<vtkIdType>(k), colours[k][0], colours[k][1], colours[k][2], 1.0);
  return lut;
}

/// A categorical table: fragment_colour(k) for the k-th stable id of `bodies`, the same in
/// every frame; every other id maps to the NaN colour, kSmallFragmentColour.
vtkSmartPointer<vtkLookupTable> fragment_table(const std::vector<int>& bodies) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->IndexedLookupOn();
  lut->SetNumberOfTableValues(std::max<vtkIdType>(1, static_cast<vtkIdType>(bodies.size())));
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const Rgb c = fragment_colour(k);
    lut->SetTableValue(static_cast<vtkIdType>(k), c[0], c[1], c[2], 1.0);
    lut->SetAnnotation(vtkVariant(bodies[k]), std::to_string(bodies[k]));
  }
  lut->SetNanColor(kSmallFragmentColour[0], kSmallFragmentColour[1], kSmallFragmentColour[2], 1.0);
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

}  // namespace

RenderResult render_run(const RenderOptions& opt) {
#if defined(__SANITIZE_ADDRESS__)
  // The sanitized test suite (scripts/test): what VTK and the OpenGL driver it loads allocate
  // while rendering, and keep to the end (the driver is unloaded before the leak check, so its
  // frames have no name to suppress), is theirs, not a leak of gannet's.
  const __lsan::ScopedDisabler not_gannets_leaks;
#endif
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
  if (opt.range && !((*opt.range)[0] < (*opt.range)[1]))
    throw InputError(
        {"--range", 0}, "",
        fmt::format("the range [{:g}, {:g}] is empty", (*opt.range)[0], (*opt.range)[1]),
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
  const ColourScale scale_bar = make_colour_scale(opt.field, opt.range, quantile(magnitudes, 0.99));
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
    const fs::path png = frame_file(out_dir, result.frames);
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
  for (std::size_t k = result.frames; fs::exists(frame_file(out_dir, k), ec); ++k)
    fs::remove(frame_file(out_dir, k), ec);

  if (opt.animate) result.animation = write_animation(out_dir, result.frames);
  return result;
}

}  // namespace gannet::postproc