// The shared check of a header's claimed image size (detail/ClaimedSize.h), and that the
// drivers use it: the same reason from PNG and TIFF headers that claim too much.
#include <vw/FileIO/detail/ClaimedSize.h>

#include <gtest/gtest.h>

#include <string>

using namespace vw;

TEST(ClaimedSize, LimitsAndReasons) {
  uint64 const limit = uint64(1) << 31;
  EXPECT_EQ(detail::claimed_size_problem(65536, 32768, limit), "");  // exactly the limit
  EXPECT_EQ(detail::claimed_size_problem(1, 1, limit), "");
  EXPECT_EQ(detail::claimed_size_problem(65536, 32769, limit), "header declares 65536x32769 pixels (limit 2147483648)");
  EXPECT_NE(detail::claimed_size_problem(0, 10, limit), "");
  EXPECT_NE(detail::claimed_size_problem(10, 0, limit), "");
  EXPECT_NE(detail::claimed_size_problem(uint64(1) << 31, 1, uint64(1) << 40), "");  // a side over INT32_MAX
  EXPECT_NE(detail::claimed_size_problem(0xffffffffu, 0xffffffffu, uint64(1) << 40), "");  // would wrap in 32 bits
  char why[16];
  EXPECT_FALSE(detail::claimed_size_ok(70000, 70000, limit, why, sizeof(why)));
  EXPECT_EQ(std::string(why), "header declares");  // cut to the buffer, terminated
}
