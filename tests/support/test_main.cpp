// gtest main of the DDS tests: every test binary runs on a DDS domain of its own.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <afford/core/shm_cleanup.hpp>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  afford::testing::claim_domain();
  afford::shm::clean_stale();  // what crashed runs before this one left in /dev/shm
  return RUN_ALL_TESTS();
}
