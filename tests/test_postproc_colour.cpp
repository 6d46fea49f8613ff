// The colours of gannet render: round ranges and ticks with their unit, and the maps' shapes.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "postproc/colour_map.hpp"

namespace {

using namespace gannet::postproc;

/// CIE L* (0 black to 100 white) of an sRGB colour: the lightness a perceptual map orders.
double luma(const Rgb& c) {
  auto linear = [](double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double y = 0.2126 * linear(c[0]) + 0.7152 * linear(c[1]) + 0.0722 * linear(c[2]);
  return y > 216.0 / 24389.0 ? 116.0 * std::cbrt(y) - 16.0 : y * 24389.0 / 27.0;
}

TEST(ColourScale, PressureIsSymmetricWithRoundEndsInMPaOrKPa) {
  // Reference: 7.3 MPa / 3 = 2.43 -> a step of 2.5 MPa, P = 3 steps = 7.5 MPa.
  const ColourScale mpa = make_colour_scale(RenderField::kPressure, std::nullopt, 7.3e6);
  EXPECT_DOUBLE_EQ(mpa.lo, -7.5e6);
  EXPECT_DOUBLE_EQ(mpa.hi, 7.5e6);
  EXPECT_EQ(mpa.title, "pressure [MPa]");
  const std::vector<double> ticks{-7.5, -5.0, -2.5, 0.0, 2.5, 5.0, 7.5};
  ASSERT_EQ(mpa.ticks.size(), ticks.size());
  for (std::size_t k = 0; k < ticks.size(); ++k) EXPECT_NEAR(mpa.ticks[k], ticks[k], 1e-12);
  // Reference: 950 Pa / 3 -> a step of 500 Pa, P = 1 kPa, in kPa.
  const ColourScale kpa = make_colour_scale(RenderField::kPressure, std::nullopt, 950.0);
  EXPECT_DOUBLE_EQ(kpa.hi, 1000.0);
  EXPECT_EQ(kpa.title, "pressure [kPa]");
  EXPECT_EQ(kpa.ticks, (std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}));
}

TEST(ColourScale, SpeedStartsAtZeroAndAGivenRangeIsKept) {
  // Reference: 2.718 m/s / 4 -> a step of 1 m/s, [0, 3].
  const ColourScale speed = make_colour_scale(RenderField::kVelocity, std::nullopt, 2.718);
  EXPECT_EQ(speed.lo, 0.0);
  EXPECT_DOUBLE_EQ(speed.hi, 3.0);
  EXPECT_EQ(speed.title, "speed [m/s]");
  EXPECT_EQ(speed.ticks, (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
  // A given range: kept as it is, ticks a round step (4 MPa / 5 -> 1 MPa) apart inside it.
  const ColourScale given =
      make_colour_scale(RenderField::kPressure, std::array<double, 2>{-1.3e6, 2.9e6}, 1.0);
  EXPECT_EQ(given.lo, -1.3e6);
  EXPECT_EQ(given.hi, 2.9e6);
  EXPECT_EQ(given.ticks, (std::vector<double>{-1.0, 0.0, 1.0, 2.0}));
}

TEST(ColourScale, NiceStepsAndQuantiles) {
  EXPECT_DOUBLE_EQ(nice_step(0.3), 0.5);
  EXPECT_DOUBLE_EQ(nice_step(2.43e6), 2.5e6);
  EXPECT_DOUBLE_EQ(nice_step(6.0), 10.0);
  EXPECT_DOUBLE_EQ(nice_step(2.0), 2.0);
  std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_EQ(quantile(v, 0.0), 1.0);
  EXPECT_EQ(quantile(v, 0.5), 3.0);
  EXPECT_EQ(quantile(v, 1.0), 5.0);
  std::vector<double> none;
  EXPECT_EQ(quantile(none, 0.99), 0.0);
}

TEST(ColourMap, PressureDivergesFromANeutralZero) {
  const std::vector<Rgb> c = continuous_colours(RenderField::kPressure, -1.0, 1.0, 257);
  const Rgb& zero = c[128];
  EXPECT_NEAR(zero[0], zero[1], 0.03);  // grey: no hue at 0
  EXPECT_NEAR(zero[1], zero[2], 0.03);
  EXPECT_GT(c.front()[2], c.front()[0]);  // blue below
  EXPECT_GT(c.back()[0], c.back()[2]);    // red above
  // Lightness falls away from 0 on both sides, and about equally.
  for (std::size_t k = 129; k < c.size(); ++k) EXPECT_LT(luma(c[k]), luma(c[k - 1]) + 1e-6);
  for (std::size_t k = 0; k < 128; ++k) EXPECT_LT(luma(c[k]), luma(c[k + 1]) + 1e-6);
  EXPECT_NEAR(luma(c.front()), luma(c.back()), 2.0);  // both ends L* = 38 (Moreland)
  // An asymmetric range keeps 0 neutral: [-1, 3] in 5 colours has 0 at its second.
  const std::vector<Rgb> a = continuous_colours(RenderField::kPressure, -1.0, 3.0, 5);
  EXPECT_NEAR(a[1][0], zero[0], 1e-9);
  EXPECT_NEAR(a[1][2], zero[2], 1e-9);
}

TEST(ColourMap, SpeedDarkensSteadily) {
  const std::vector<Rgb> c = continuous_colours(RenderField::kVelocity, 0.0, 2.0, 64);
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_LT(luma(c[k]), luma(c[k - 1])) << k;
  EXPECT_LT(luma(c.front()), 90.0);  // not the white of the background (L* = 100)
}

TEST(ColourMap, FragmentsTakeDark2InOrder) {
  // Reference: ColorBrewer Dark2, #1b9e77 then #d95f02, repeating after 8.
  const Rgb first = fragment_colour(0), second = fragment_colour(1);
  EXPECT_NEAR(first[0] * 255, 27, 1e-9);
  EXPECT_NEAR(first[1] * 255, 158, 1e-9);
  EXPECT_NEAR(first[2] * 255, 119, 1e-9);
  EXPECT_NEAR(second[0] * 255, 217, 1e-9);
  EXPECT_EQ(fragment_colour(8), first);
}

}  // namespace
