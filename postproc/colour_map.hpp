#pragma once
// The colours of `gannet render` (render.hpp): a field's colour range, its round ticks and their
// unit, and the colour maps, which are VTK's (colour_map.cpp). No VTK type appears here.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "postproc/render.hpp"

namespace gannet::postproc {

/// A colour range and its ticks.
struct ColourScale {
  double lo = 0.0, hi = 1.0;  ///< the range, in the field's SI unit (Pa, m/s)
  double unit = 1.0;          ///< SI per unit shown: 1e6 for MPa, 1e3 for kPa, else 1
  std::string title;          ///< the colour bar's title with the unit shown: "pressure [MPa]"
  std::vector<double> ticks;  ///< the ticks, in the unit shown, round multiples of one step
};

/// The range and ticks of `field` (pressure or velocity): `range` when given (lo < hi), ticks a
/// round step apart inside it; else from `robust`, the magnitude that the range must hold (a
/// quantile, > 0; 1 when not): pressure +-P, P `robust` rounded up to 3 round steps, and speed
/// [0, `robust` rounded up to 4 round steps], so that both ends are ticks. The unit shown is MPa,
/// kPa or Pa by the range's larger end, m/s for the speed.
ColourScale make_colour_scale(RenderField field, std::optional<std::array<double, 2>> range,
                              double robust);

/// The smallest of 1, 2, 2.5 and 5 x 10^k that is at least x (> 0): a round tick step.
double nice_step(double x);

/// The q-quantile (q in [0, 1], the nearest rank) of `v`, which it reorders; 0 when v is empty.
double quantile(std::vector<double>& v, double q);

using Rgb = std::array<double, 3>;  ///< red, green, blue in [0, 1]

/// `n` (>= 2) colours evenly over [lo, hi] (lo < hi), from VTK's colour functions. Pressure:
/// the diverging cool-warm map (Moreland 2009, the end points of ParaView's "Cool to Warm", in
/// vtkColorTransferFunction's diverging colour space) with its neutral grey at 0 and the same
/// colour for the same |p| either side, when lo < 0 < hi. Speed: ColorBrewer's sequential
/// blue-purple (vtkColorSeries) interpolated in CIE Lab, from its third class: the first two are
/// nearly the white of the background.
std::vector<Rgb> continuous_colours(RenderField field, double lo, double hi, int n);

/// Fragments with at least this many particles in some frame have a colour of their own (a body,
/// as the volume bookkeeping counts one: docs/design.md).
inline constexpr int kBodyParticles = 30;
/// The colour of the fragments that never have kBodyParticles: a neutral grey.
inline constexpr Rgb kSmallFragmentColour{0.62, 0.62, 0.62};
/// The colour of the k-th fragment that has one, in id order: ColorBrewer's Dark2
/// (vtkColorSeries), which repeats after its 8 colours.
Rgb fragment_colour(std::size_t k);

}  // namespace gannet::postproc
