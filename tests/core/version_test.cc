// Tests of hotrack/version.h: the linked library's version matches the headers'.
#include <gtest/gtest.h>
#include <hotrack/version.h>

#include <string>

namespace {

#define HOTRACK_TEST_STR2(x) #x
#define HOTRACK_TEST_STR(x) HOTRACK_TEST_STR2(x)

TEST(Version, LinkedLibraryMatchesTheHeaders) {
  EXPECT_EQ(hotrack::versionString(), HOTRACK_VERSION_STRING);
}

TEST(Version, StringMatchesTheNumbers) {
  const std::string expected = std::to_string(HOTRACK_VERSION_MAJOR) + "." +
                               std::to_string(HOTRACK_VERSION_MINOR) + "." +
                               std::to_string(HOTRACK_VERSION_PATCH);
  EXPECT_EQ(std::string(HOTRACK_VERSION_STRING), expected);
  EXPECT_EQ(hotrack::versionString(), expected);
}

// docs/api.md, "Version": the ABI version is MAJOR from 1.0 on, 0_MINOR before.
TEST(Version, AbiNamespaceIsNamedAfterTheAbiVersion) {
  const std::string abi = HOTRACK_VERSION_MAJOR == 0
                              ? "v0_" + std::to_string(HOTRACK_VERSION_MINOR)
                              : "v" + std::to_string(HOTRACK_VERSION_MAJOR);
  EXPECT_EQ(std::string(HOTRACK_TEST_STR(HOTRACK_ABI_NAMESPACE)), abi);
}

}  // namespace
