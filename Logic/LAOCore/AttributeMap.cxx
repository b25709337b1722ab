#include "LAOCore/AttributeMap.h"

#include "LAOCore/Error.h"

#include <cerrno>
#include <climits>
#include <cstdlib>

namespace lao {

const std::string& requireAttribute(const AttributeMap& m, const std::string& key, const char* owner) {
  const auto it = m.find(key);
  if (it == m.end()) throw Error(cat(owner, ": attribute '", key, "' is missing"));
  return it->second;
}

bool parseBool(const std::string& s, const char* what) {
  if (s == "1" || s == "true") return true;
  if (s == "0" || s == "false") return false;
  throw Error(cat(what, ": '", s, "' is not a boolean, expected true/false or 1/0"));
}

int parseInt(const std::string& s, const char* what) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX)
    throw Error(cat(what, ": '", s, "' is not an integer"));
  return static_cast<int>(v);
}

} // namespace lao
