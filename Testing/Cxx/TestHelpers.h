#pragma once
// Small helpers shared by the test suites.
#include "LAOCore/Error.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

namespace lao::test {

// The lao::Error message f throws, or "" when it throws none (then the test's find() fails visibly).
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A fresh folder per test, removed afterwards.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = cat("lao-test-", ::getpid(), "-", info->test_suite_name(), "-", info->name());
    std::replace(name.begin(), name.end(), '/', '_'); // parameterised names contain '/'
    path = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  std::string str() const { return path.string(); }
  std::string write(const std::string& name, const std::string& text) const { // a text file in it
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
};

// v rotated about axis (Rodrigues).
inline glm::dvec3 rotate(const glm::dvec3& v, glm::dvec3 axis, double degrees) {
  axis = glm::normalize(axis);
  const double a = degrees * M_PI / 180.0;
  return v * std::cos(a) + glm::cross(axis, v) * std::sin(a) + axis * glm::dot(axis, v) * (1 - std::cos(a));
}

} // namespace lao::test
