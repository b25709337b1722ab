#pragma once
// The string map every parameter object writes to and reads from; MRML nodes store it as XML attributes.
#include <map>
#include <string>

namespace lao {
using AttributeMap = std::map<std::string, std::string>;

// Value of a required attribute; throws lao::Error naming `owner` and `key` when it is absent.
const std::string& requireAttribute(const AttributeMap& m, const std::string& key, const char* owner);
bool parseBool(const std::string& s, const char* what);
int parseInt(const std::string& s, const char* what);
} // namespace lao
