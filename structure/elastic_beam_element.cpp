#include "structure/elastic_beam_element.hpp"

#include <cmath>

namespace gannet::structure::beam_element {
namespace {

// An angle brought to (-pi, pi], rad.
double wrap(double angle) {
  return std::atan2(std::sin(angle), std::cos(angle));
}

Vec2 left_normal(Vec2 a) {
  return {-a.y, a.x};
}  // k x a

}  // namespace

Frame frame_of(const Reference& r, const Current& c) {
  Frame fr;
  // The chord as the reference chord plus the relative displacement: x2 - x1 would carry the
  // round-off of the nodes' coordinates (eps |x|), which EA/L0 turns into force noise.
  const Vec2 d0 = r.length * r.direction;
  fr.chord = d0 + c.relative;
  fr.length = norm(fr.chord);
  fr.e1 = (1.0 / fr.length) * fr.chord;
  fr.e2 = left_normal(fr.e1);
  // (l^2 - L0^2) / (l + L0) = (d + d0) . (d - d0) / (l + L0): no cancellation when it is tiny.
  fr.stretch = dot(fr.chord + d0, c.relative) / (fr.length + r.length);
  // The chord's rigid rotation from the reference, in (-pi, pi].
  const double alpha = std::atan2(cross(r.direction, fr.e1), dot(r.direction, fr.e1));
  fr.phi1 = wrap(c.theta1 - alpha);
  fr.phi2 = wrap(c.theta2 - alpha);
  return fr;
}

double internal_force(const Reference& r, const Frame& fr, const Section& s, Vector6& f,
                      Matrix6* k) {
  // Local forces of the linear local theory: N = EA/L0 stretch, [M1 M2] = EI/L0 [4 2; 2 4] [phi1
  // phi2].
  const double l0 = r.length;
  const double kn = s.ea / l0, kb = s.ei / l0;
  const double n = kn * fr.stretch;
  const double m1 = kb * (4.0 * fr.phi1 + 2.0 * fr.phi2);
  const double m2 = kb * (2.0 * fr.phi1 + 4.0 * fr.phi2);
  // B = d(stretch, phi1, phi2)/dq, with g = e2 / l (d beta = g . d chord):
  //   stretch: [-e1, 0, e1, 0]; phi1: [g, 1, -g, 0]; phi2: [g, 0, -g, 1].
  const Vec2 e1 = fr.e1, g = (1.0 / fr.length) * fr.e2;
  const Vector6 b_u{-e1.x, -e1.y, 0.0, e1.x, e1.y, 0.0};
  const Vector6 b_1{g.x, g.y, 1.0, -g.x, -g.y, 0.0};
  const Vector6 b_2{g.x, g.y, 0.0, -g.x, -g.y, 1.0};
  for (int i = 0; i < 6; ++i) f[i] = b_u[i] * n + b_1[i] * m1 + b_2[i] * m2;
  if (k != nullptr) {
    // Material part B^T K_l B, then the geometric part from dB/dq: on the chord,
    // A = N/l e2 e2^T + (M1 + M2)/l^2 (e1 e2^T + e2 e1^T), with blocks [A -A; -A A] on (x1, x2).
    Matrix6& kk = *k;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        kk[6 * i + j] = kn * b_u[i] * b_u[j] + kb * (4.0 * b_1[i] * b_1[j] + 2.0 * b_1[i] * b_2[j] +
                                                     2.0 * b_2[i] * b_1[j] + 4.0 * b_2[i] * b_2[j]);
    const Vec2 e2 = fr.e2;
    const double cn = n / fr.length, cm = (m1 + m2) / (fr.length * fr.length);
    const double a[2][2] = {{cn * e2.x * e2.x + cm * 2.0 * e1.x * e2.x,
                             cn * e2.x * e2.y + cm * (e1.x * e2.y + e2.x * e1.y)},
                            {cn * e2.y * e2.x + cm * (e1.y * e2.x + e2.y * e1.x),
                             cn * e2.y * e2.y + cm * 2.0 * e1.y * e2.y}};
    constexpr int kTranslation[2][2] = {{0, 1}, {3, 4}};  // (node, component) -> element dof
    for (int na = 0; na < 2; ++na)
      for (int nb = 0; nb < 2; ++nb) {
        const double sign = na == nb ? 1.0 : -1.0;
        for (int p = 0; p < 2; ++p)
          for (int q = 0; q < 2; ++q)
            kk[6 * kTranslation[na][p] + kTranslation[nb][q]] += sign * a[p][q];
      }
  }
  return 0.5 * kn * fr.stretch * fr.stretch +
         kb * (2.0 * fr.phi1 * fr.phi1 + 2.0 * fr.phi1 * fr.phi2 + 2.0 * fr.phi2 * fr.phi2);
}

PointMap map_point(const Current& c, const Frame& fr, double xi, double offset) {
  // Hermite cubics: the transverse deflection from the chord is l (h2 phi1 + h4 phi2), its slope
  // psi = h2' phi1 + h4' phi2. The point: p = x1 + xi d + wt J d + offset n, with d the chord,
  // J d = k x d, wt = h2 phi1 + h4 phi2 and n the chord's normal turned by psi.
  const double h2 = xi * (1.0 - xi) * (1.0 - xi), h4 = xi * xi * (xi - 1.0);
  const double dh2 = (1.0 - xi) * (1.0 - 3.0 * xi), dh4 = xi * (3.0 * xi - 2.0);
  const double wt = h2 * fr.phi1 + h4 * fr.phi2;
  const double psi = dh2 * fr.phi1 + dh4 * fr.phi2;
  const Vec2 jd = left_normal(fr.chord);
  const Vec2 t = std::cos(psi) * fr.e1 + std::sin(psi) * fr.e2;  // the section's tangent
  const Vec2 n = left_normal(t);
  PointMap m;
  m.position = c.x1 + xi * fr.chord + wt * jd + offset * n;
  m.normal = n;
  // d phi_i = d theta_i - g . d chord, d beta = g . d chord (g = e2 / l), d n = -t (d beta + d
  // psi):
  //   dp = dx1 + C d chord + (h2 J d - offset h2' t) d theta1 + (h4 J d - offset h4' t) d theta2,
  //   C = xi I + wt J - (h2 + h4) (J d) g^T - offset (1 - h2' - h4') t g^T.
  const Vec2 g = (1.0 / fr.length) * fr.e2;
  const double ca = h2 + h4, cb = offset * (1.0 - dh2 - dh4);
  // C's columns: C e_x and C e_y.
  const Vec2 cx{xi - ca * jd.x * g.x - cb * t.x * g.x, wt - ca * jd.y * g.x - cb * t.y * g.x};
  const Vec2 cy{-wt - ca * jd.x * g.y - cb * t.x * g.y, xi - ca * jd.y * g.y - cb * t.y * g.y};
  m.dp_dq[0] = Vec2{1.0, 0.0} - cx;
  m.dp_dq[1] = Vec2{0.0, 1.0} - cy;
  m.dp_dq[2] = h2 * jd - (offset * dh2) * t;
  m.dp_dq[3] = cx;
  m.dp_dq[4] = cy;
  m.dp_dq[5] = h4 * jd - (offset * dh4) * t;
  return m;
}

}  // namespace gannet::structure::beam_element
