#pragma once
// Small helpers shared by the test suites.
#include "Error.h"

#include <functional>
#include <string>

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

} // namespace lao::test
