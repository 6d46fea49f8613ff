// Stable fragment ids: a fragment keeps its id while it persists; when one splits, the larger
// part keeps it and the smaller one gets a new id; a new fragment gets a new id.
#include <gtest/gtest.h>

#include "postproc/fragment_tracker.hpp"

using gannet::postproc::FragmentTracker;

TEST(FragmentTracker, KeepsIdsThroughRenumberingAndSplits) {
  FragmentTracker tracker;
  // Six particles in one fragment.
  EXPECT_EQ(tracker.update({0, 1, 2, 3, 4, 5}, {0, 0, 0, 0, 0, 0}, 1), (std::vector<int>{0}));
  // Split 4 + 2: the raw numbering puts the small part first; the large part keeps id 0.
  EXPECT_EQ(tracker.update({0, 1, 2, 3, 4, 5}, {1, 1, 1, 1, 0, 0}, 2), (std::vector<int>{1, 0}));
  // Reordered particles, one removed, one added (id 6) and a flying particle (-1): ids persist.
  EXPECT_EQ(tracker.update({5, 4, 3, 2, 1, 6}, {0, 0, 1, 1, -1, 1}, 2), (std::vector<int>{1, 0}));
  // A fragment of new particles only gets a new id.
  EXPECT_EQ(tracker.update({2, 3, 6, 7, 8}, {0, 0, 0, 1, 1}, 2), (std::vector<int>{0, 2}));
}

TEST(FragmentTracker, RejectsMismatchedArrays) {
  FragmentTracker tracker;
  EXPECT_THROW(tracker.update({0, 1}, {0}, 1), std::invalid_argument);
}
