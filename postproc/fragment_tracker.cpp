#include "postproc/fragment_tracker.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>

#include "common/serial.hpp"

namespace gannet::postproc {

std::vector<int> FragmentTracker::update(const std::vector<std::uint64_t>& particle_ids,
                                         const std::vector<int>& fragment, int count) {
  if (particle_ids.size() != fragment.size())
    throw std::invalid_argument("FragmentTracker::update: one fragment per particle");
  const auto n = static_cast<std::size_t>(count);
  std::vector<int> size(n, 0);
  std::vector<std::map<int, int>> votes(n);  // previous stable id -> particles that carry it
  for (std::size_t i = 0; i < fragment.size(); ++i) {
    const int f = fragment[i];
    if (f < 0) continue;
    ++size[f];
    if (auto it = last_.find(particle_ids[i]); it != last_.end()) ++votes[f][it->second];
  }
  // The largest fragments choose first, so that the larger part of a split keeps the id.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> stable(n, -1);
  std::vector<char> taken(static_cast<std::size_t>(next_), 0);
  for (int f : order) {
    int best = -1, best_votes = 0;
    for (const auto& [id, v] : votes[f])
      if (!taken[id] && v > best_votes) best = id, best_votes = v;
    if (best < 0) {
      best = next_++;
      taken.push_back(0);
    }
    taken[best] = 1;
    stable[f] = best;
  }
  last_.clear();
  for (std::size_t i = 0; i < fragment.size(); ++i)
    if (fragment[i] >= 0) last_[particle_ids[i]] = stable[fragment[i]];
  return stable;
}

void FragmentTracker::write_state(serial::Writer& out) const {
  out("last", last_), out("next", next_);
}

void FragmentTracker::read_state(serial::Reader& in) {
  in("last", last_), in("next", next_);
  for (const auto& [id, fragment] : last_)
    if (fragment < 0 || fragment >= next_) in.fail("a fragment id out of range");
}

}  // namespace gannet::postproc
