#pragma once
// One co-rotational 2D Euler-Bernoulli frame element (Crisfield's formulation): the element's
// rigid motion is taken out by a frame along its current chord, and the local strains (axial
// stretch, two end rotations relative to the chord) stay small even when the beam deflects and
// rotates a lot. Dofs per node: displacements u, w (m) and rotation theta (rad), from the
// reference configuration; element dofs are ordered u1, w1, theta1, u2, w2, theta2.
// Used by ElasticBeam; it knows nothing of targets or of IDA.

#include <array>

#include "common/vec2.hpp"

namespace gannet::structure::beam_element {

/// An element's reference configuration.
struct Reference {
  Vec2 start;      ///< its first node, m
  Vec2 direction;  ///< unit vector from its first node to its second
  double length;   ///< L0, m (> 0)
};

/// Its current configuration.
struct Current {
  Vec2 x1, x2;    ///< node positions, m
  Vec2 relative;  ///< u2 - u1, the nodes' relative displacement, m (the stretch from it, not from
                  ///< x2 - x1)
  double theta1, theta2;  ///< node rotations from the reference, rad (unbounded)
};

/// The co-rotated frame of an element in its current configuration.
struct Frame {
  Vec2 chord;      ///< x2 - x1, m
  double length;   ///< |x2 - x1|, m
  Vec2 e1, e2;     ///< the unit chord and its left normal (e2 = k x e1)
  double stretch;  ///< length - L0, m (computed without cancellation)
  double phi1;     ///< theta1 minus the chord's rotation, in (-pi, pi], rad
  double phi2;     ///< theta2 minus the chord's rotation, in (-pi, pi], rad
};

/// The frame of the current configuration c of the element with reference r.
Frame frame_of(const Reference& r, const Current& c);

/// Axial stiffness EA (N/m, per metre of depth) and bending stiffness EI (N m, per metre of depth).
struct Section {
  double ea;
  double ei;
};

/// Element dofs, forces and matrices: 6 entries (u1, w1, theta1, u2, w2, theta2).
using Vector6 = std::array<double, 6>;
using Matrix6 = std::array<double, 36>;  ///< row-major

/// The internal force (N/m on translations, N m/m on rotations) into f, and the tangent stiffness
/// into k when k is not null (its exact derivative, symmetric). Returns the strain energy, J/m.
double internal_force(const Reference& r, const Frame& fr, const Section& s, Vector6& f,
                      Matrix6* k);

/// A material point of the element, the point at `offset` (m) along the section normal from the
/// axis at xi in [0, 1]: its current position and its derivatives by the 6 element dofs.
struct PointMap {
  Vec2 position;              ///< m
  std::array<Vec2, 6> dp_dq;  ///< d position / d dof: m/m for translations, m/rad for rotations
  Vec2 normal;                ///< the unit section normal there (the axis' left normal, rotated)
};

/// The point at xi (0 at node 1, 1 at node 2) and `offset` (m), on the cubic Hermite axis of the
/// co-rotated frame (its transverse deflection from the chord is the local Hermite cubic of phi1,
/// phi2). Velocities are dp_dq . q', and dp_dq^T f maps a point force f to nodal loads that have
/// the same total force and moment (the map reproduces rigid motions exactly).
PointMap map_point(const Current& c, const Frame& fr, double xi, double offset);

}  // namespace gannet::structure::beam_element
