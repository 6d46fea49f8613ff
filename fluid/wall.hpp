#pragma once
// What the fluid sees of the targets: wall nodes as flat arrays, each tagged with an owner id
// (docs/design.md). Nothing here knows what a plate, a beam or a Box2D body is.

#include <array>
#include <cstddef>
#include <vector>

namespace gannet::fluid {

/// The wall nodes of every target, at t^{n+1}: positions, velocities, owner and surface segments.
struct WallNodes {
  std::vector<double> x, y;    ///< positions at t^{n+1}, m
  std::vector<double> vx, vy;  ///< velocities at t^{n+1}, m/s
  std::vector<int> owner;      ///< id of the target that owns each node (coupling's index)
  /// Wall surface pieces: consecutive nodes along a target's surface, as index pairs (a, b);
  /// the fluid side is on the left of a -> b.
  std::vector<std::array<int, 2>> segments;

  std::size_t size() const { return x.size(); }
};

/// What the fluid gives back at each wall node after a step.
struct WallLoads {
  std::vector<double> fx, fy;  ///< force of the fluid on the wall at each node, N/m
  std::vector<double> p;       ///< fluid pressure at each node, Pa (0 where the node is dry)
  std::vector<char> wet;       ///< 1 where the node belongs to a kept fluid triangle
};

/// For each wall node, the segments that touch it, as compressed rows: the segments of node j
/// are segment[start[j]] .. segment[start[j + 1] - 1].
struct WallAdjacency {
  std::vector<int> start;    ///< size: wall nodes + 1
  std::vector<int> segment;  ///< indices into WallNodes::segments

  WallAdjacency(std::size_t wall_count, const std::vector<std::array<int, 2>>& segments);
};

}  // namespace gannet::fluid
