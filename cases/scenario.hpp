#pragma once
// The scenario builder: a resolved CaseDef becomes particles, targets and a coupled simulation.
// Also the exact geometry of the body shapes (BodyDef::shape), used by resolve_case().

#include <memory>
#include <vector>

#include "cases/case_def.hpp"
#include "common/vec2.hpp"
#include "coupling/simulation.hpp"
#include "fluid/particles.hpp"
#include "structure/target.hpp"

namespace gannet::cases {

/// Seeds a body's particles at spacing close to h, m, with the body's velocity.
/// - rectangle: a lattice, corners included, so that its triangles cover exactly the area;
/// - bird_flat: the same, in the bird's frame (rows across the axis, an even number of columns
///   so that a particle sits at the tip);
/// - bird_hemi: the straight part as a lattice; the nose's arc sampled at arc length ~h (a
///   particle at the tip); the nose's interior filled by the lattice's rows continued, keeping
///   the points at least 0.5 h from the arc.
fluid::Particles seed_body(const BodyDef& body, double h);

/// The area, m^2, of the alpha shape (alpha = 1.2, MeshParams{h, 1.2, 0.4}) of the particles
/// alone (no walls): the sum of the kept triangles' areas.
double alpha_shape_area(const fluid::Particles& particles, double h);

/// The exact area of the body's shape, m^2.
double body_area(const BodyDef& body);
/// The axis-aligned bounding box of the body's shape, m.
Box body_box(const BodyDef& body);
/// The width of the body's shape along the unit vector u, m (its length for a bird moving
/// along its direction).
double body_extent(const BodyDef& body, Vec2 u);
/// The distance from the body's shape to the segment [a, b], m; 0 when they meet.
double body_segment_distance(const BodyDef& body, Vec2 a, Vec2 b);
/// Whether p lies in the body's shape grown by tol, m.
bool body_contains(const BodyDef& body, Vec2 p, double tol = 0.0);

/// Builds the target of a TargetDef by its registered type. Throws std::invalid_argument for an
/// unknown type or a definition its type's check() rejects.
std::unique_ptr<structure::Target> build_target(const TargetDef& t);

/// Builds the simulation of a resolved case, with `extra` targets after the case's (built by the
/// caller: a Python target). @pre def was resolved by resolve_case().
std::unique_ptr<coupling::Simulation> build_simulation(
    const CaseDef& def, std::vector<std::unique_ptr<structure::Target>> extra = {});

}  // namespace gannet::cases
