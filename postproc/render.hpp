#pragma once
// `gannet render`: PNG frames of a finished (or running) run, and an animation of them.
// It reads what the runner wrote (fluid.pvd, targets.pvd, vtk/*.vtu|vtp, case.resolved.toml)
// and never the solver's state. No VTK type appears here.

#include <cstddef>
#include <filesystem>
#include <string>

namespace gannet::postproc {

/// The point field that colours the fluid.
enum class RenderField { kPressure, kVelocity, kFragment };

/// Parses "pressure", "velocity" or "fragment"; throws std::invalid_argument otherwise.
RenderField parse_render_field(const std::string& name);

struct RenderOptions {
  std::filesystem::path run_dir;               ///< the --out folder of a run
  RenderField field = RenderField::kPressure;  ///< the colouring
  std::size_t every = 1;                       ///< render every N-th frame of fluid.pvd (>= 1)
  int width = 1280, height = 720;              ///< image size, px
  bool animate = true;                         ///< write render/animation.mp4 (or .gif)
};

struct RenderResult {
  std::size_t frames = 0;           ///< PNGs written: render/frame_00000.png, ...
  std::filesystem::path animation;  ///< the animation written, empty when none
};

/// Renders the run in options.run_dir into run_dir/render/:
/// - frame_XXXXX.png (numbered 0, 1, ... over the rendered frames), each written atomically:
///   the fluid triangles coloured by the field, with a colour range fixed over all frames and a
///   colour bar; the targets of the same time as dark outlines; the time in ms, the case name
///   and a scale bar. 2D parallel camera fitted to the union of all frames, white background.
/// - view.json: the world-to-pixel map of every frame, pixel (column, row from the top) =
///   (origin_px[0] + scale * x, origin_px[1] - scale * y), scale in px per m.
/// - animation.mp4 (ffmpeg, libx264, yuv420p, 25 fps) when ffmpeg is on PATH, else
///   animation.gif with ImageMagick's convert, else a message on stderr naming the package.
/// Throws InputError (exit 2) when the folder, fluid.pvd or a file it lists is missing or
/// unreadable; std::runtime_error when no X display can be had (see ScopedDisplay).
RenderResult render_run(const RenderOptions& options);

}  // namespace gannet::postproc
