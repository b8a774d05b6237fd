#pragma once
// Shared by the io tests of bsfit's inputs: fitting `file` must fail with a DataError that names
// the file and whose reason contains `words`.
#include <bsolid/errors.hpp>
#include <bsolid/io/fit_input.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

inline void expect_data_error(const std::filesystem::path& file, const std::string& words,
                              const bsolid::io::FitOptions& options = {}) {
  try {
    bsolid::io::fit_input_file(file, options);
    ADD_FAILURE() << "no error; expected one with: " << words;
  } catch (const bsolid::DataError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}
