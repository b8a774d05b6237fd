#pragma once
// Temporary files of the gtest cases: a fresh folder per case, since ctest runs the cases of one
// binary as parallel processes, and whole-file text in and out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace bsolid::test {

/// BSOLID_TEST_TMP/suite/<the running case's name>, emptied and made anew.
inline std::filesystem::path fresh_folder(const std::string& suite) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(BSOLID_TEST_TMP) / suite / info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `p` as it is (binary).
inline void put(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// The bytes of `p` ("" when it cannot be read).
inline std::string get(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace bsolid::test
