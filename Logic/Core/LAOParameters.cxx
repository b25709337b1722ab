#include "LAOParameters.h"

#include "Error.h"
#include "ParameterTable.h"

#include <algorithm>

namespace lao {

// Every member function is a loop over the field table (ParameterTable.cxx), the one place a field is
// declared; the enums' names and parsers live there too.

void LAOParameters::validate() const {
  for (const ParameterField& f : parameterFields()) validateRange(f, *this);
  for (const ParameterField& f : parameterFields()) validateRule(f, *this); // conditions across fields
}

AttributeMap LAOParameters::toAttributes() const {
  AttributeMap m;
  m["version"] = std::to_string(Version);
  for (const ParameterField& f : parameterFields()) m[f.key] = formatField(f, *this);
  return m;
}

LAOParameters LAOParameters::fromAttributes(const AttributeMap& m, const LAOParameters& base) {
  if (const auto v = m.find("version"); v != m.end()) {
    const int version = parseInt(v->second, "LAOParameters version");
    if (version < 1 || version > Version)
      throw Error(cat("LAOParameters version ", version, ": this build reads versions 1 to ", Version));
  }
  LAOParameters p = base;
  for (const ParameterField& f : parameterFields())
    if (const auto v = m.find(f.key); v != m.end()) parseField(f, p, v->second);
  p.validate();
  return p;
}

bool LAOParameters::operator==(const LAOParameters& o) const {
  const auto& fields = parameterFields();
  return std::all_of(fields.begin(), fields.end(),
                     [&](const ParameterField& f) { return fieldEquals(f, *this, o); });
}

} // namespace lao
