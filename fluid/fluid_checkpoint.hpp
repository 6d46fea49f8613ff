#pragma once
// The fluid's part of a run's checkpoint (docs/design.md, "Checkpoints"): every member of
// FluidSolver::State and of what it holds, in binary, exactly. Each struct lists its fields
// once, for writing and reading both (common/serial.hpp); a new member of one of them is one
// line here, and the static_asserts below stop the build until it is listed.

#include "common/serial.hpp"
#include "fluid/fluid_solver.hpp"

namespace gannet::fluid {

// P is the struct or the const struct: one list for the writer and the reader.

template <class A, class P>
void fields(A& a, P& p) requires std::is_same_v<std::remove_const_t<P>, Particles> {
  static_assert(serial::field_count<Particles>() == 11,
                "a member of fluid::Particles is missing from its checkpoint: list it here");
  a("x", p.x), a("y", p.y), a("vx", p.vx), a("vy", p.vy), a("p", p.p);
  a("volume", p.volume), a("dilatation", p.dilatation), a("mass", p.mass), a("flags", p.flags);
  a("id", p.id);
  a("next_id", p.next_id);
}

template <class A, class M>
void fields(A& a, M& m) requires std::is_same_v<std::remove_const_t<M>, Mesh> {
  static_assert(serial::field_count<Mesh>() == 8,
                "a member of fluid::Mesh is missing from its checkpoint: list it here");
  a("particle_count", m.particle_count), a("wall_count", m.wall_count);
  a("triangles", m.triangles), a("free_surface", m.free_surface), a("free_edges", m.free_edges);
  a("in_element", m.in_element), a("fragment", m.fragment), a("fragment_count", m.fragment_count);
}

template <class A, class W>
void fields(A& a, W& w) requires std::is_same_v<std::remove_const_t<W>, WallNodes> {
  static_assert(serial::field_count<WallNodes>() == 6,
                "a member of fluid::WallNodes is missing from its checkpoint: list it here");
  a("x", w.x), a("y", w.y), a("vx", w.vx), a("vy", w.vy), a("owner", w.owner);
  a("segments", w.segments);
}

template <class A, class L>
void fields(A& a, L& l) requires std::is_same_v<std::remove_const_t<L>, WallLoads> {
  static_assert(serial::field_count<WallLoads>() == 4,
                "a member of fluid::WallLoads is missing from its checkpoint: list it here");
  a("fx", l.fx), a("fy", l.fy), a("p", l.p), a("wet", l.wet);
}

template <class A, class S>
void fields(A& a, S& s) requires std::is_same_v<std::remove_const_t<S>, FluidSolver::State> {
  static_assert(serial::field_count<FluidSolver::State>() == 10,
                "a member of FluidSolver::State is missing from its checkpoint: list it here");
  a("particles", s.particles), a("x_before", s.x_before), a("y_before", s.y_before);
  a("mesh", s.mesh), a("walls", s.walls), a("loads", s.loads), a("wall_slip", s.wall_slip);
  a("wall_wet_time", s.wall_wet_time), a("has_walls", s.has_walls), a("steps", s.steps);
}

/// Writes the fluid's state at the end of its last step.
inline void write_checkpoint(serial::Writer& out, const FluidSolver& fluid) {
  out("fluid", fluid.save_state());
}

/// Reads what write_checkpoint wrote into a solver built from the same FluidDef: it then steps
/// as the one that wrote it. Throws serial::FormatError.
inline void read_checkpoint(serial::Reader& in, FluidSolver& fluid) {
  FluidSolver::State state;
  in("fluid", state);
  const std::size_t n = state.particles.size();
  const Particles& p = state.particles;
  for (std::size_t size : {p.y.size(), p.vx.size(), p.vy.size(), p.p.size(), p.volume.size(),
                           p.dilatation.size(), p.mass.size(), p.flags.size(), p.id.size()})
    if (size != n) in.fail("the particle arrays differ in length");
  fluid.restore_state(state);
}

}  // namespace gannet::fluid
