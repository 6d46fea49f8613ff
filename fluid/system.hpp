#pragma once
// The monolithic PSPG system of one step (docs/design.md, "One time step"): the numbering of its
// unknowns, its sparsity pattern with where each element entry goes, and its assembly. Nodes are
// indexed as in Mesh: particles first, then wall nodes.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "common/vec2.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/mesh.hpp"
#include "fluid/pspg.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

/// The unknowns of one node. Velocity dofs live in the node's frame: (x, y), or (t, n) on a
/// free-slip wall. A dof index of -1 means the value is imposed.
struct NodeDofs {
  std::array<int, 2> u{-1, -1};
  std::array<double, 2> u_imposed{0.0, 0.0};  ///< m/s, in the node's frame
  bool rotated = false;
  double tx = 1.0, ty = 0.0;  ///< frame: dof 0 along (tx, ty), dof 1 along (-ty, tx)
  int p = -1;                 ///< -1: p = 0 imposed
};

/// The numbering of the unknowns of one mesh.
struct DofMap {
  std::vector<NodeDofs> nodes;    ///< per node
  int count = 0;                  ///< unknowns
  std::vector<char> is_pressure;  ///< per unknown: 1 for a pressure, 0 for a velocity
  int pinned = 0;                 ///< connected parts whose pressure was pinned at one node

  /// The global dofs of a triangle's local dofs (u1, v1, p1, ..., p3), -1 where imposed.
  std::array<int, 9> element_dofs(const std::array<int, 3>& t) const;
  /// Node n's velocity in (x, y), m/s, from a solution vector (imposed values where no dof).
  Vec2 velocity(std::size_t n, const Eigen::VectorXd& x) const;
  /// Node n's pressure, Pa, from a solution vector (0 where imposed).
  double pressure(std::size_t n, const Eigen::VectorXd& x) const;
  /// The solution vector of nodal velocities (vx, vy), m/s, and pressures p, Pa.
  Eigen::VectorXd to_vector(const std::vector<double>& vx, const std::vector<double>& vy,
                            const std::vector<double>& p) const;
};

/// Numbers the unknowns of the nodes in elements: wall nodes take the wall velocity (no slip),
/// or only its normal part (free slip: `tangents` holds the unit wall tangent at each wall node,
/// zero at a corner, which takes the wall velocity; empty for no slip), free-surface particles p =
/// 0, and a connected part of the domain with no p = 0 node gets its pressure pinned at one node,
/// or it would be singular. `particles` is the particle count of the mesh.
DofMap number_dofs(const Mesh& mesh, std::size_t particles, const WallNodes& walls,
                   const std::vector<Vec2>& tangents);

/// Nodal fields that the assembly reads, per node.
struct NodalFields {
  std::vector<double> x, y;    ///< the configuration the operators are evaluated on, m
  std::vector<double> un, vn;  ///< velocity at t^n, m/s
  /// The weakly compressible model's per-node terms (ElementCompression); empty for the
  /// incompressible fluid. (continuity_un, continuity_vn): u^n with a sliding wall node's own
  /// velocity in place of the fluid's slip, m/s.
  std::vector<double> rho, beta, compression_rhs, continuity_un, continuity_vn;
};

/// The element system of triangle t on the fields' configuration. Throws NumericalError when
/// the triangle is inverted there; `iteration` (0-based Picard iteration) is for the message.
ElementSystem element_system(const std::array<int, 3>& t, const NodalFields& f,
                             const ElementParams& q, int iteration);

/// The wall shear of a modelled boundary layer (free_slip.hpp, boundary_layer_friction): a
/// force on each particle next to a sliding wall node, and the equal and opposite force on the
/// wall nodes, N/m (per metre of depth).
struct WallFriction {
  std::vector<Vec2> on_particles;  ///< per particle, on the fluid
  std::vector<Vec2> on_walls;      ///< per wall node, on the wall
};

/// The monolithic matrix and right side on a fixed pattern, built once per remesh, and the
/// pressure Schur approximation of the block preconditioner on the pressure unknowns (in
/// increasing order): the sum over elements of max(dt, tau_e)/rho L_e, with L_e the element's
/// pressure Laplacian (with every boundary node fixed in u or p, the continuity block is (1 -
/// tau/dt) D).
class PspgSystem {
 public:
  /// The pattern of the system on `mesh` numbered by `dofs`; with `with_schur` the Schur
  /// approximation's too; `surface`, the elements that have the PSPG term
  /// (stabilised_elements). @pre dofs was numbered on mesh.
  PspgSystem(const Mesh& mesh, const DofMap& dofs, bool with_schur,
             PspgSurface surface = PspgSurface::paper);

  /// Assembles A and b from scratch; the Schur approximation too when `schur` (and it was
  /// built). `area_change` holds, per element, the area change over the step that its
  /// continuity rows impose, m^2: (q, div u) = (q, s) with s its rate over the element's area
  /// (the mass correction); empty for none. Throws NumericalError on an inverted element.
  /// `friction`, when given, adds its forces on the particles to their momentum rows.
  void assemble(const Mesh& mesh, const DofMap& dofs, const NodalFields& f, const ElementParams& q,
                const std::vector<double>& area_change, int iteration, bool schur,
                const WallFriction* friction = nullptr);

  const SparseMatrix& matrix() const { return a_; }
  const Eigen::VectorXd& rhs() const { return b_; }
  /// The Schur approximation, s m^3/kg (dt/rho times a dimensionless L); empty if not built.
  const SparseMatrix& schur() const { return s_; }

 private:
  SparseMatrix a_;
  Eigen::VectorXd b_;
  std::vector<int> slot_;  ///< per element, 81 entries: the index in a_'s values, or -1
  SparseMatrix s_;
  std::vector<int> s_slot_;       ///< per value of a_: the index in s_'s values, or -1
  std::vector<char> stabilised_;  ///< per element: 1 if it has the PSPG term
};

/// Per element, 1 if it has the PSPG term. Under PspgSurface::paper, all. Under
/// PspgSurface::conservative, an element with a free-surface vertex (its pressure imposed)
/// has none, unless a vertex of free pressure would then be in no element with the term (a wall
/// node under the edge of a film, say), whose pressure would be held by nothing but the
/// incompressibility constraint.
std::vector<char> stabilised_elements(const Mesh& mesh, const DofMap& dofs, PspgSurface surface);

}  // namespace gannet::fluid
