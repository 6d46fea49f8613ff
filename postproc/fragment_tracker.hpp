#pragma once
// Stable fragment ids over time (fragments.csv): a fragment keeps its id while it persists, and
// when one splits the larger part keeps it. Plain arrays in: particle ids and their fragments.

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace gannet::serial {
class Writer;
class Reader;
}  // namespace gannet::serial

namespace gannet::postproc {

class FragmentTracker {
 public:
  /// Given each particle's persistent id and its fragment in [0, count) (-1: none), returns the
  /// stable id of each of the `count` fragments. Call once per output time, in time order.
  std::vector<int> update(const std::vector<std::uint64_t>& particle_ids,
                          const std::vector<int>& fragment, int count);
  /// What it remembers of the last call, into and out of a run's checkpoint.
  void write_state(serial::Writer& out) const;
  void read_state(serial::Reader& in);

 private:
  std::unordered_map<std::uint64_t, int> last_;  ///< particle id -> stable fragment id, last call
  int next_ = 0;                                 ///< the next new stable id
};

}  // namespace gannet::postproc
