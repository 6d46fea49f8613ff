// Tests of the body shapes (cases/scenario.hpp, cases/case_reader.hpp): the birds of
// docs/validation.md, "Geometry of gannet's cases" (Cerquaglia et al. 2017, sec. 4):
// the hemispherical-ended bird (R = 60 mm, length 3R = 180 mm) and the flat-ended bird of the
// same width and area (length A/(2R) = 167.12 mm), area 4R^2 + pi R^2/2 = 0.020055 m^2.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "common/error.hpp"
#include "fluid/mesh.hpp"

namespace gannet::cases {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 0.06;  // m, docs/validation.md

BodyDef hemi() {
  BodyDef b;
  b.name = "bird";
  b.shape = "bird_hemi";
  b.tip = {0.0, 0.015};
  b.radius = kR;
  b.length = 3.0 * kR;
  b.velocity = {0.0, -100.0};
  return b;
}

BodyDef flat() {
  BodyDef b = hemi();
  b.shape = "bird_flat";
  b.length = (4.0 * kR * kR + 0.5 * kPi * kR * kR) / (2.0 * kR);  // A / (2R) = 167.12 mm
  return b;
}

TEST(Bodies, FlatAndHemiHaveTheReferenceArea) {
  // docs/validation.md: area 4R^2 + pi R^2/2 = 0.020055 m^2 for both birds (4 significant digits).
  EXPECT_NEAR(body_area(hemi()), 0.020055, 5e-7);
  EXPECT_NEAR(body_area(flat()), body_area(hemi()), 1e-15);
  EXPECT_NEAR(flat().length, 0.16712, 5e-6);
}

struct SeedCase {
  const char* shape;
  double h;
};

class Seeding : public ::testing::TestWithParam<SeedCase> {
 protected:
  BodyDef body() const { return std::string(GetParam().shape) == "bird_hemi" ? hemi() : flat(); }
};

TEST_P(Seeding, AlphaShapeCoversTheShape) {
  // The alpha shape (alpha = 1.2) of the seeded particles covers the exact area within 2%.
  const BodyDef b = body();
  const double h = GetParam().h;
  const fluid::Particles P = seed_body(b, h);
  const double area = alpha_shape_area(P, h), exact = body_area(b);
  RecordProperty("particles", static_cast<int>(P.size()));
  std::printf("%s h = %g m: %zu particles, alpha-shape area %.6g m^2, exact %.6g m^2 (%+.3f%%)\n",
              b.shape.c_str(), h, P.size(), area, exact, 100.0 * (area / exact - 1.0));
  EXPECT_NEAR(area / exact, 1.0, 0.02);
}

TEST_P(Seeding, ParticlesAreInsideAtLeastHalfASpacingApartWithATipParticle) {
  const BodyDef b = body();
  const double h = GetParam().h;
  const fluid::Particles P = seed_body(b, h);
  ASSERT_GT(P.size(), 0u);
  double tip = 1e300, closest = 1e300;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec2 p{P.x[i], P.y[i]};
    EXPECT_TRUE(body_contains(b, p, 1e-9)) << "particle " << i << " at " << p.x << ", " << p.y;
    EXPECT_EQ(P.vx[i], b.velocity.x);
    EXPECT_EQ(P.vy[i], b.velocity.y);
    tip = std::min(tip, norm(p - b.tip));
    for (std::size_t j = i + 1; j < P.size(); ++j)
      closest = std::min(closest, std::hypot(P.x[j] - p.x, P.y[j] - p.y));
  }
  EXPECT_LE(tip, 1e-9);
  EXPECT_GE(closest, 0.5 * h * (1.0 - 1e-12));  // 0.5 h, to round-off
}

TEST_P(Seeding, NoElementNeedsRefiningAtTheStart) {
  // The solver adds a particle in each element larger than (1 + omega) h^2/2, omega = 0.5
  // (fluid_solver.cpp): a well-seeded bird has none, so its first step adds no particle.
  const BodyDef b = body();
  const double h = GetParam().h;
  const fluid::Particles P = seed_body(b, h);
  const fluid::Mesh mesh = fluid::build_mesh(P.x, P.y, {}, {}, {}, fluid::MeshParams{h, 1.2, 0.4});
  double largest = 0.0;
  for (const auto& t : mesh.triangles) {
    const auto i = static_cast<std::size_t>(t[0]), j = static_cast<std::size_t>(t[1]),
               k = static_cast<std::size_t>(t[2]);
    largest = std::max(
        largest, std::abs(fluid::signed_area(P.x[i], P.y[i], P.x[j], P.y[j], P.x[k], P.y[k])));
  }
  EXPECT_LE(largest, 1.5 * 0.5 * h * h);
  EXPECT_EQ(mesh.fragment_count, 1);
}

TEST_P(Seeding, RotatedBirdIsTheSameBird) {
  // A bird pointing along +x seeds the same particles, rotated: same count and area.
  BodyDef b = body();
  const double h = GetParam().h;
  const fluid::Particles down = seed_body(b, h);
  b.direction = {1.0, 0.0};
  const fluid::Particles right = seed_body(b, h);
  EXPECT_EQ(down.size(), right.size());
  EXPECT_NEAR(alpha_shape_area(right, h), alpha_shape_area(down, h), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Birds, Seeding,
    ::testing::Values(SeedCase{"bird_hemi", 0.006}, SeedCase{"bird_hemi", 0.003},
                      SeedCase{"bird_flat", 0.006}, SeedCase{"bird_flat", 0.003}),
    [](const ::testing::TestParamInfo<SeedCase>& p) {
      return fmt::format("{}_{}mm", p.param.shape, static_cast<int>(std::lround(p.param.h * 1e3)));
    });

TEST(Bodies, GeometryOfTheHemiBird) {
  const BodyDef b = hemi();
  // Moving along its direction, its extent is its length.
  EXPECT_NEAR(body_extent(b, {0.0, -1.0}), 0.18, 1e-15);
  EXPECT_NEAR(body_extent(b, {1.0, 0.0}), 0.12, 1e-15);
  const Box box = body_box(b);
  EXPECT_NEAR(box.lo.x, -0.06, 1e-15);
  EXPECT_NEAR(box.hi.x, 0.06, 1e-15);
  EXPECT_NEAR(box.lo.y, 0.015, 1e-15);
  EXPECT_NEAR(box.hi.y, 0.195, 1e-15);
  // The gap to the plate y = 0 is the tip's height; a plate through the nose meets it.
  EXPECT_NEAR(body_segment_distance(b, {-0.4, 0.0}, {0.4, 0.0}), 0.015, 1e-15);
  EXPECT_EQ(body_segment_distance(b, {-0.4, 0.03}, {0.4, 0.03}), 0.0);
  // Off the axis the round nose is farther from a plate than the flat one: from the plate
  // x >= 0.05, y = 0, the nearest point of the nose is on the line to its centre (0, 0.075).
  const double x = 0.05;
  EXPECT_NEAR(body_segment_distance(b, {x, 0.0}, {x + 1.0, 0.0}), std::hypot(x, 0.015 + kR) - kR,
              1e-12);
  EXPECT_NEAR(body_segment_distance(flat(), {x, 0.0}, {x + 1.0, 0.0}), 0.015, 1e-15);
}

// --- The reader -----------------------------------------------------------------------------

std::string bird_case(const std::string& body_lines) {
  return fmt::format(R"([case]
name = "b"

[fluid]
spacing = 0.006

[[body]]
name = "bird"
{}velocity = [0.0, -100.0]

[[target]]
name = "plate"
type = "rigid_plate"
start = [-0.4, 0.0]
end = [0.4, 0.0]
)",
                     body_lines);
}

const char* const kHemiLines =
    "shape = \"bird_hemi\"\ntip = [0.0, 0.015]\nradius = 0.06\nlength = 0.18\n";

void expect_input_error(const std::string& text, const std::string& key, bool resolve = false) {
  try {
    const CaseDef def = read_case_string(text, "<t>", {});
    if (resolve) resolve_case(def);
    ADD_FAILURE() << "no InputError for " << key << " in\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(BodiesReader, ReadsAndResolvesABird) {
  const CaseDef def = resolve_case(read_case_string(bird_case(kHemiLines), "<t>", {}));
  ASSERT_EQ(def.bodies.size(), 1u);
  const BodyDef& b = def.bodies[0];
  EXPECT_EQ(b.shape, "bird_hemi");
  EXPECT_EQ(b.radius, 0.06);
  EXPECT_EQ(b.length, 0.18);
  EXPECT_EQ(b.direction.x, 0.0);
  EXPECT_EQ(b.direction.y, -1.0);  // the default
  // end = auto: (gap + 1.2 length) / u0 = (0.015 + 1.2 * 0.18) / 100.
  EXPECT_NEAR(*def.time.end, (0.015 + 1.2 * 0.18) / 100.0, 1e-15);
  // The round trip writes the bird's keys only.
  const std::string text = to_toml(def);
  EXPECT_EQ(text.find("center ="), std::string::npos) << text;
  EXPECT_NE(text.find("radius = 0.06"), std::string::npos) << text;
  const CaseDef again = read_case_string(text, "<to_toml>", {});
  EXPECT_EQ(again.bodies[0].tip.y, b.tip.y);
  EXPECT_EQ(again.bodies[0].length, b.length);
  EXPECT_EQ(again.time.end, def.time.end);
}

TEST(BodiesReader, BadBirdsAreInputErrors) {
  // A missing radius names the key and the keys a bird takes.
  expect_input_error(bird_case("shape = \"bird_hemi\"\ntip = [0.0, 0.015]\nlength = 0.18\n"),
                     "body.bird.radius");
  try {
    read_case_string(bird_case("shape = \"bird_flat\"\ntip = [0.0, 0.015]\nlength = 0.18\n"), "<t>",
                     {});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tip, radius, length"), std::string::npos) << e.what();
  }
  expect_input_error(
      bird_case("shape = \"bird_hemi\"\ntip = [0.0, 0.015]\nradius = 0.0\nlength = 0.18\n"),
      "body.bird.radius");
  expect_input_error(
      bird_case("shape = \"bird_hemi\"\ntip = [0.0, 0.015]\nradius = -0.06\nlength = 0.18\n"),
      "body.bird.radius");
  // length < 2R for a hemi.
  expect_input_error(
      bird_case("shape = \"bird_hemi\"\ntip = [0.0, 0.015]\nradius = 0.06\nlength = 0.1\n"),
      "body.bird.length");
  expect_input_error(bird_case(std::string(kHemiLines) + "direction = [0.0, 0.0]\n"),
                     "body.bird.direction");
  // A rectangle's key on a bird, and a bird's key on a rectangle.
  expect_input_error(bird_case(std::string(kHemiLines) + "size = [0.1, 0.1]\n"), "body.bird.size");
  expect_input_error(
      bird_case("shape = \"rectangle\"\ncenter = [0.0, 0.1]\nsize = [0.1, 0.1]\nradius = 0.06\n"),
      "body.bird.radius");
  // Resolve: overlapping the plate, and too small for the spacing.
  expect_input_error(
      bird_case("shape = \"bird_hemi\"\ntip = [0.0, 0.002]\nradius = 0.06\nlength = 0.18\n"),
      "body.bird", true);
  expect_input_error(
      bird_case("shape = \"bird_flat\"\ntip = [0.0, 0.015]\nradius = 0.004\nlength = 0.18\n"),
      "body.bird", true);
}

}  // namespace
}  // namespace gannet::cases
