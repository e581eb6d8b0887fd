// Test entry point: after all tests, fails the run if any destroyed instance
// received validation messages that no test took and checked.
#include <gtest/gtest.h>

#include "runtime/instance.h"

namespace {

class NoUnclaimedValidationMessages : public ::testing::Environment {
 public:
  void TearDown() override {
    EXPECT_EQ(ptn::rt::Instance::unclaimed_validation_messages(), 0u)
        << "validation messages were reported and not checked by any test (see stderr)";
  }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new NoUnclaimedValidationMessages);
  return RUN_ALL_TESTS();
}
