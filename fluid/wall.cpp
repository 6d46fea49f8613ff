#include "fluid/wall.hpp"

#include <numeric>

namespace gannet::fluid {

WallAdjacency::WallAdjacency(std::size_t wall_count,
                             const std::vector<std::array<int, 2>>& segments)
    : start(wall_count + 1, 0), segment(2 * segments.size()) {
  for (const auto& s : segments) ++start[s[0] + 1], ++start[s[1] + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < segments.size(); ++k)
    for (int end : segments[k]) segment[fill[end]++] = static_cast<int>(k);
}

}  // namespace gannet::fluid
