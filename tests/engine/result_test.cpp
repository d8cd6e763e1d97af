// SPDX-License-Identifier: MIT
#include "engine/base/result.h"

#include <gtest/gtest.h>

namespace seed {
namespace {

// The one formatter of user errors (the CLI's stderr, the GUI's status line): "file: field:
// reason", an empty part left out with its separator, so no "file: : reason".
TEST(Error, MessageNeverShowsAnEmptyField) {
  EXPECT_EQ((Error{"s.json", "/camera/width", "must be > 0"}.message()), "s.json: /camera/width: must be > 0");
  EXPECT_EQ((Error{"/nonexistent.nii", "", "no such file"}.message()), "/nonexistent.nii: no such file");
  EXPECT_EQ((Error{"", "--shard", "expected i/N"}.message()), "--shard: expected i/N");
  EXPECT_EQ((Error{"", "", "cancelled"}.message()), "cancelled");
}

}  // namespace
}  // namespace seed
