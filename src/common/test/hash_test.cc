#include "pourplan/common/hash.h"

#include <gtest/gtest.h>

namespace pourplan {
namespace {

TEST(HashTest, KnownFnv1aVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(ToHex(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
}

TEST(HashTest, CanonicalTextSeparatesCloseDoubles) {
  std::string a, b;
  AppendCanonical(a, 0.1);
  AppendCanonical(b, 0.1 + 1e-17 * 0.1 + 1.4e-17);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, "0.10000000000000001;");
}

}  // namespace
}  // namespace pourplan
