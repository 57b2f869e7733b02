// gtest main of the DDS tests: every test binary runs on a DDS domain of its own.
#include <gtest/gtest.h>

#include "test_support.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  afford::testing::claim_domain();
  return RUN_ALL_TESTS();
}
