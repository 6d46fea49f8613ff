// The alpha-shape, the free surface, the fragments and the contact test (docs/design.md, "One time
// step").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "fluid/mesh.hpp"

using namespace gannet::fluid;

namespace {

struct Points {
  std::vector<double> x, y;
  void lattice(int nx, int ny, double h, double x0 = 0.0, double y0 = 0.0) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) x.push_back(x0 + i * h), y.push_back(y0 + j * h);
  }
};

double mesh_area(const Mesh& m, const Points& p) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += signed_area(p.x[t[0]], p.y[t[0]], p.x[t[1]], p.y[t[1]], p.x[t[2]], p.y[t[2]]);
  return a;
}

const MeshParams kParams{0.01, 1.2, 0.6};

}  // namespace

// A lattice's cells are co-circular, and either diagonal is Delaunay. The mesh of a lattice
// symmetric about x = 0 is its own mirror image: every triangle's mirror image is a triangle
// (its corners matched to 1e-3 h), so the diagonals rise to the right of the axis and fall to its
// left.
TEST(AlphaShape, AMirrorSymmetricLatticeHasAMirrorSymmetricMesh) {
  const double h = kParams.h;
  Points p;
  p.lattice(21, 9, h, -10.0 * h);
  const Mesh m = build_mesh(p.x, p.y, {}, {}, {}, kParams);
  auto key = [&](const std::array<int, 3>& t, double sign) {
    std::array<std::pair<long, long>, 3> k;
    for (int i = 0; i < 3; ++i)
      k[i] = {std::lround(sign * p.x[t[i]] / h * 1e3), std::lround(p.y[t[i]] / h * 1e3)};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::set<std::array<std::pair<long, long>, 3>> triangles;
  for (const auto& t : m.triangles) triangles.insert(key(t, 1.0));
  int mirrored = 0;
  for (const auto& t : m.triangles) mirrored += triangles.count(key(t, -1.0)) > 0;
  EXPECT_EQ(mirrored, static_cast<int>(m.triangles.size()));
  EXPECT_EQ(m.triangles.size(), 2u * 20u * 8u);
}

// A square lattice of n x n particles at spacing h: every lattice cell gives two triangles
// (circumradius h/sqrt(2) < 1.2 h), the area is exactly (n-1)^2 h^2, and the free surface is
// exactly the 4(n-1) perimeter particles.
TEST(AlphaShape, SquareLatticeKeepsAllTrianglesAndItsPerimeterIsTheFreeSurface) {
  const int n = 11;
  const double h = kParams.h;
  Points p;
  p.lattice(n, n, h);
  const Mesh m = build_mesh(p.x, p.y, {}, {}, {}, kParams);
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * (n - 1) * (n - 1)));
  EXPECT_NEAR(mesh_area(m, p), (n - 1) * (n - 1) * h * h, 1e-12 * h * h);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool perimeter = i == 0 || j == 0 || i == n - 1 || j == n - 1;
      EXPECT_EQ(static_cast<bool>(m.free_surface[j * n + i]), perimeter)
          << "particle " << i << "," << j;
    }
  EXPECT_EQ(m.fragment_count, 1);
}

// Two 6 x 6 blocks 2.5 h apart. A triangle bridging a gap g has a circumradius of at least g/2, so
// a gap above 2 alpha h = 2.4 h can never be bridged: two fragments, and the free surface is both
// perimeters. Closer (1.5 h apart, above alpha h but bridgeable by triangles of circumradius
// (g^2 + h^2/4)/(2g) = 0.83 h) they join into one fragment.
TEST(AlphaShape, BlocksFartherApartThanTwiceAlphaHAreTwoFragments) {
  const double h = kParams.h;
  for (const auto& [gap, fragments] : {std::pair{2.5, 2}, std::pair{1.5, 1}}) {
    Points p;
    p.lattice(6, 6, h);
    p.lattice(6, 6, h, 5 * h + gap * h, 0.0);
    const Mesh m = build_mesh(p.x, p.y, {}, {}, {}, kParams);
    EXPECT_EQ(m.fragment_count, fragments) << "gap " << gap << " h";
    if (fragments == 2) {
      EXPECT_NE(m.fragment[0], m.fragment[36]);
      EXPECT_NEAR(mesh_area(m, p), 2 * 25 * h * h, 1e-12 * h * h);
    }
  }
}

// Triangles of wall nodes only are dropped; a block one spacing above a wall (gap h > 0.6 h) is
// not in contact, and half a spacing above it (gap 0.5 h < 0.6 h) it is.
TEST(ContactTest, FluidWallTrianglesNeedAGapBelowTheContactDistance) {
  const double h = kParams.h;
  std::vector<double> wx, wy;
  std::vector<std::array<int, 2>> segments;
  for (int i = 0; i <= 10; ++i) wx.push_back(i * h), wy.push_back(0.0);
  for (int i = 0; i < 10; ++i) segments.push_back({i, i + 1});
  for (const auto& [gap, contact] : {std::pair{1.0, false}, std::pair{0.5, true}}) {
    Points p;
    p.lattice(5, 3, h, 3 * h, gap * h);
    const Mesh m = build_mesh(p.x, p.y, wx, wy, segments, kParams);
    bool touches = false;
    for (const auto& t : m.triangles) {
      const int walls = m.is_wall(t[0]) + m.is_wall(t[1]) + m.is_wall(t[2]);
      EXPECT_LT(walls, 3);
      touches = touches || walls > 0;
    }
    EXPECT_EQ(touches, contact) << "gap " << gap << " h";
    // In contact the wall segments under the block are boundaries but not free surface, so the
    // middle of the bottom row is interior; the top row is free surface either way.
    EXPECT_EQ(static_cast<bool>(m.free_surface[2]), !contact);
    EXPECT_TRUE(m.free_surface[12]);
  }
}

TEST(HilbertOrder, IsAPermutation) {
  Points p;
  p.lattice(17, 13, 0.1);
  auto order = hilbert_order(p.x, p.y);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
}

// Two blocks on a wall, joined only by a film one particle thick lying on it: every triangle of
// the film touches the wall, so it is no bridge of fluid. They are two fragments, and the film
// is shared out: each of its particles goes to the block nearer along it.
TEST(Fragments, AFilmOneParticleThickOnAWallDoesNotJoinTwoBodies) {
  const double h = kParams.h;
  std::vector<double> wx, wy;
  std::vector<std::array<int, 2>> segments;
  for (int i = 0; i <= 30; ++i) wx.push_back(i * h), wy.push_back(0.0);
  for (int i = 0; i < 30; ++i) segments.push_back({i, i + 1});  // fluid above (on the left)
  Points p;
  p.lattice(5, 4, h, 2 * h, 0.5 * h);   // block A, x in [2h, 6h]
  p.lattice(5, 4, h, 21 * h, 0.5 * h);  // block B, x in [21h, 25h]
  const std::size_t film_begin = p.x.size();
  for (int i = 7; i <= 20; ++i) p.x.push_back(i * h), p.y.push_back(0.5 * h);  // the film
  const Mesh m = build_mesh(p.x, p.y, wx, wy, segments, kParams);
  EXPECT_EQ(m.fragment_count, 2);
  const int a = m.fragment[0], b = m.fragment[20];
  EXPECT_NE(a, b);
  for (std::size_t i = film_begin; i < p.x.size(); ++i) {
    ASSERT_TRUE(m.in_element[i]) << "film particle at x = " << p.x[i] / h << " h";
    const double x = p.x[i] / h;
    if (x < 13.0) {
      EXPECT_EQ(m.fragment[i], a) << "x = " << x << " h";
    }
    if (x > 14.0) {
      EXPECT_EQ(m.fragment[i], b) << "x = " << x << " h";
    }
  }
}

// Two walls that meet with a gap narrower than the contact distance are one wall to the fluid:
// the gate of cases/gate_dam_break.toml, clamped 0.5 mm (0.2 h) under the tank wall above it,
// with the water seeded 0.6 h off both (contact distance 0.7 h). The particle just below the
// junction is 0.6 h from the gate but 0.71 h from the upper wall's first segment; the triangle
// it makes with the upper wall's first node and the particle above must not be a hole, whose
// two particles would be free surface (p = 0) at mid-depth of the water.
TEST(ContactTest, AJunctionOfTwoWallsNarrowerThanTheContactDistanceIsNoHole) {
  const double h = 0.0025;  // m
  const MeshParams params{h, 1.2, 0.7};
  std::vector<double> wx, wy;
  std::vector<std::array<int, 2>> segments;
  auto polyline = [&](double y0, double y1, int n) {
    const int first = static_cast<int>(wx.size());
    for (int k = 0; k <= n; ++k) wx.push_back(0.1), wy.push_back(y0 + (y1 - y0) * k / n);
    for (int k = 0; k < n; ++k) segments.push_back({first + k, first + k + 1});
  };
  polyline(0.001, 0.080, 32);   // the gate's wet face, up to its clamped corner
  polyline(0.0805, 0.160, 32);  // the tank wall above it
  Points p;
  const double dx = 0.097 / 39.0, dy = 0.1385 / 55.0;  // the case's lattice
  for (int j = 0; j <= 55; ++j)
    for (int i = 0; i < 8; ++i) p.x.push_back(0.0985 - i * dx), p.y.push_back(0.0015 + j * dy);
  const Mesh m = build_mesh(p.x, p.y, wx, wy, segments, params);
  for (std::size_t k = 0; k < p.x.size(); ++k) {
    const bool wetted_column = p.x[k] > 0.098, inner_row = p.y[k] > 0.002 && p.y[k] < 0.139;
    if (wetted_column && inner_row) {
      EXPECT_FALSE(m.free_surface[k]) << "particle at (" << p.x[k] << ", " << p.y[k] << ") m";
    }
  }
}
