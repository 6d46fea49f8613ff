#pragma once
// `gannet render`: PNG frames of a finished (or running) run, and an animation of them.
// It reads what the runner wrote (fluid.pvd, targets.pvd, vtk/*.vtu|vtp, case.resolved.toml)
// and never the solver's state. No VTK type appears here.

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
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
  /// The colour range [lo, hi], lo < hi, in Pa or m/s; nullopt: the robust default (pressure:
  /// +-P, P the 99th percentile of |p| over the frames' particles rounded up to a round number;
  /// speed: [0, its 99th percentile rounded up]). Unused for fragments.
  std::optional<std::array<double, 2>> range;
  int width = 0;        ///< image width, px (even); 0: fitted to the view's aspect, 640 to 1600
  int height = 720;     ///< image height, px (even)
  bool animate = true;  ///< write render/animation.mp4 (or .gif)
};

struct RenderResult {
  std::size_t frames = 0;           ///< PNGs written: render/frame_00000.png, ...
  std::filesystem::path animation;  ///< the animation written, empty when none
};

/// Renders the run in options.run_dir into run_dir/render/:
/// - frame_XXXXX.png (numbered 0, 1, ... over the rendered frames), each written atomically:
///   the fluid triangles and their outline, coloured by the field: pressure on a diverging
///   cool-warm map centred on 0, speed on a sequential ColorBrewer map, both over one range for
///   every frame, with a colour bar of round ticks in kPa, MPa or m/s; fragments in a
///   categorical palette, one colour per stable id (fragments.csv) in every frame, a neutral grey
///   for those never 30 particles or more. The targets of the same time (deformed) as dark
///   outlines; the case name, the time in ms and a scale bar. A 2D parallel view of the region
///   the fluid occupies over the frames (its positions' 0.2% to 99.8% quantiles, and a margin),
///   the same in every frame, white background.
/// - view.json: the world-to-pixel map of every frame, pixel (column, row from the top) =
///   (origin_px[0] + scale * x, origin_px[1] - scale * y), scale in px per m.
/// - animation.mp4 (ffmpeg, libx264, yuv420p, 25 fps, its index first: +faststart) when ffmpeg
///   is on PATH, else animation.gif with ImageMagick's convert, else a message on stderr.
/// Throws InputError (exit 2) when the folder, fluid.pvd or a file it lists is missing or
/// unreadable; std::runtime_error when no X display can be had (see ScopedDisplay).
RenderResult render_run(const RenderOptions& options);

}  // namespace gannet::postproc
