#pragma once
// Engine errors: what failed, the offending value and what was expected (docs/ARCHITECTURE.md, "Errors").
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace lao {

class Error : public std::runtime_error {
public:
  // what: the one line a user sees; detail: a library's own report (ITK, Teem, GDCM), for --verbose only.
  explicit Error(const std::string& what, std::string detail = {})
      : std::runtime_error(what), detail_(std::move(detail)) {}
  const std::string& detail() const { return detail_; }

private:
  std::string detail_;
};

// The machine, not the input, is missing something (no X server, no GL when it was forced): the CLI exits
// with 2 for these, 1 for bad input.
class EnvironmentError : public Error {
public:
  explicit EnvironmentError(const std::string& what) : Error(what) {}
};

// Builds a message from streamable parts: throw Error(cat("radius ", r, " mm: expected > 0")).
template <typename... Args> std::string cat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}

} // namespace lao
