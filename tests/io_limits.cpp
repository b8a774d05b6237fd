// io/limits.hpp: the caps on what one input may ask for, their environment overrides, the check
// every reader makes first (a regular file of bounded length) and the count product that must not
// wrap. Counts and messages are exact: nothing here is approximate.
#include <bsolid/errors.hpp>
#include <bsolid/io/limits.hpp>

#include <gtest/gtest.h>

#include "test_folder.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;
using io::Limit;

namespace {

fs::path folder() {
  return test::fresh_folder("io_limits");
}

// A cap of its own, so that no test changes the environment of the real ones.
constexpr Limit kTestLimit{"test things", "BSOLID_TEST_ONLY_LIMIT", 100};

// Sets (or unsets, with nullopt) the test cap's variable for one scope.
class ScopedVariable {
 public:
  explicit ScopedVariable(const std::optional<std::string>& value) {
    if (value)
      setenv(kTestLimit.variable, value->c_str(), 1);
    else
      unsetenv(kTestLimit.variable);
  }
  ~ScopedVariable() { unsetenv(kTestLimit.variable); }
  ScopedVariable(const ScopedVariable&) = delete;
  ScopedVariable& operator=(const ScopedVariable&) = delete;
};

// The DataError check_input_file throws for `path`, or none.
std::optional<DataError> input_refusal(const fs::path& path) {
  try {
    io::check_input_file(path);
  } catch (const DataError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace

TEST(Limits, FallbackWithoutTheVariable) {
  ScopedVariable unset(std::nullopt);
  EXPECT_EQ(io::limit_value(kTestLimit), 100u);
}

TEST(Limits, TheVariableRaisesAndLowersTheCap) {
  {
    ScopedVariable raised("5000000000");  // past 2^32: the cap is 64-bit
    EXPECT_EQ(io::limit_value(kTestLimit), 5'000'000'000u);
  }
  ScopedVariable lowered("3");
  EXPECT_EQ(io::limit_value(kTestLimit), 3u);
  EXPECT_NO_THROW(io::check_limit(kTestLimit, 3, "f.json"));
  EXPECT_THROW(io::check_limit(kTestLimit, 4, "f.json"), DataError);
}

TEST(Limits, AVariableThatIsNotAPositiveWholeNumberIsAnError) {
  for (const char* bad : {"", "0", "-5", "+5", " 5", "5 ", "5x", "1e6", "0x10", "abc",
                          "18446744073709551615", "99999999999999999999999"}) {
    ScopedVariable set(std::string{bad});
    try {
      io::limit_value(kTestLimit);
      ADD_FAILURE() << "accepted " << kTestLimit.variable << "=\"" << bad << "\"";
    } catch (const DataError&) {
      ADD_FAILURE() << "a bad variable is the environment's fault, not a file's";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(kTestLimit.variable), std::string::npos) << m;
      EXPECT_NE(m.find("not a positive whole number"), std::string::npos) << m;
      EXPECT_NE(m.find(kTestLimit.what), std::string::npos) << m;
    }
  }
}

TEST(Limits, CheckLimitNamesTheCountTheCapTheVariableAndThePlace) {
  ScopedVariable unset(std::nullopt);
  EXPECT_NO_THROW(io::check_limit(kTestLimit, 100, "in.json", "/a"));
  try {
    io::check_limit(kTestLimit, 101, "in.json", "/control_points");
    FAIL() << "101 test things passed a cap of 100";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "in.json");
    EXPECT_EQ(e.json_path(), "/control_points");
    EXPECT_EQ(e.reason(),
              "101 test things exceed the limit of 100 (set BSOLID_TEST_ONLY_LIMIT to raise it)");
  }
  // A product that saturated is said as such, not as the number 2^64 - 1.
  try {
    io::check_limit(kTestLimit, std::numeric_limits<std::uint64_t>::max(), "in.json");
    FAIL() << "a saturated count passed";
  } catch (const DataError& e) {
    EXPECT_EQ(e.reason().rfind("more than 2^64 test things", 0), 0u) << e.reason();
  }
}

TEST(Limits, TheDocumentedDefaults) {
  // README.md, "Exit codes and limits": the table a user reads.
  EXPECT_EQ(io::kControlPointLimit.fallback, 256u * 256u * 256u);
  EXPECT_EQ(io::kVoxelLimit.fallback, std::uint64_t{1} << 30);
  EXPECT_EQ(io::kMeshElementLimit.fallback, 100'000'000u);
  EXPECT_EQ(io::kInputBytesLimit.fallback, std::uint64_t{1} << 34);
  EXPECT_STREQ(io::kControlPointLimit.variable, "BSOLID_MAX_CONTROL_POINTS");
  EXPECT_STREQ(io::kVoxelLimit.variable, "BSOLID_MAX_VOXELS");
  EXPECT_STREQ(io::kMeshElementLimit.variable, "BSOLID_MAX_MESH_ELEMENTS");
  EXPECT_STREQ(io::kInputBytesLimit.variable, "BSOLID_MAX_INPUT_BYTES");
}

TEST(Limits, SaturatingProduct) {
  EXPECT_EQ(io::saturating_product({2, 3, 4}), 24u);
  EXPECT_EQ(io::saturating_product({256, 256, 256}), 16'777'216u);
  // Each factor's sign and zero: no solid or volume at all.
  EXPECT_EQ(io::saturating_product({0, 5, 5}), 0u);
  EXPECT_EQ(io::saturating_product({5, -1, 5}), 0u);
  EXPECT_EQ(io::saturating_product({-1, -1, 5}), 0u);  // two negatives do not make a positive count
  // 2^21 cubed is 2^63, within uint64; 2^22 cubed is 2^66, which would wrap to 0 unchecked.
  EXPECT_EQ(io::saturating_product({1 << 21, 1 << 21, 1 << 21}), std::uint64_t{1} << 63);
  EXPECT_EQ(io::saturating_product({1 << 22, 1 << 22, 1 << 22}),
            std::numeric_limits<std::uint64_t>::max());
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(io::saturating_product({big, 1, 1}), static_cast<std::uint64_t>(big));
  EXPECT_EQ(io::saturating_product({big, 2, 1}), std::numeric_limits<std::uint64_t>::max() - 1);
  EXPECT_EQ(io::saturating_product({big, 3, 1}), std::numeric_limits<std::uint64_t>::max());
}

TEST(Limits, ARegularFileWithinTheCapPasses) {
  const fs::path dir = folder();
  std::ofstream(dir / "in.json") << "{}";
  EXPECT_FALSE(input_refusal(dir / "in.json"));
  // Through a symbolic link too: the link is followed.
  fs::create_symlink(dir / "in.json", dir / "link.json");
  EXPECT_FALSE(input_refusal(dir / "link.json"));
}

TEST(Limits, WhatIsNotARegularFileIsRefusedBeforeItIsRead) {
  const fs::path dir = folder();
  const auto expect_refused = [](const fs::path& p, const std::string& why) {
    const auto e = input_refusal(p);
    ASSERT_TRUE(e) << p << " was accepted";
    EXPECT_EQ(e->file(), p.string());
    EXPECT_EQ(e->json_path(), "");
    EXPECT_EQ(e->reason(), why);
  };
  expect_refused(dir / "absent.json", "no such file");
  expect_refused(dir, "not a regular file (a directory): an input must be a file of known length");
  ASSERT_EQ(mkfifo((dir / "pipe").c_str(), 0600), 0) << std::strerror(errno);
  expect_refused(dir / "pipe",
                 "not a regular file (a FIFO or pipe): an input must be a file of known length");
  expect_refused("/dev/zero",
                 "not a regular file (a character device): an input must be a file of known "
                 "length");
  // A socket; its path must fit sun_path (108 bytes), so it is made in a short folder.
  const fs::path sock =
      fs::temp_directory_path() / ("bsolid-io-limits-" + std::to_string(getpid()));
  fs::remove(sock);
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(sock.string().size(), sizeof addr.sun_path);
  std::strncpy(addr.sun_path, sock.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0)
      << std::strerror(errno);
  expect_refused(sock, "not a regular file (a socket): an input must be a file of known length");
  close(fd);
  fs::remove(sock);
  // A link to nothing is a file that does not exist.
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  expect_refused(dir / "dangling", "no such file");
}

TEST(Limits, AFileLongerThanTheCapIsRefusedWithTheOverride) {
  const fs::path f = folder() / "big.json";
  std::ofstream(f) << std::string(2048, ' ');
  setenv(io::kInputBytesLimit.variable, "2047", 1);
  const auto e = input_refusal(f);
  setenv(io::kInputBytesLimit.variable, "2048", 1);
  const auto at_cap = input_refusal(f);
  unsetenv(io::kInputBytesLimit.variable);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(),
            "2048 bytes in one input file exceed the limit of 2047 (set BSOLID_MAX_INPUT_BYTES "
            "to raise it)");
  EXPECT_FALSE(at_cap) << "a file of exactly the cap is within it";
}
