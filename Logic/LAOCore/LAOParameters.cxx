#include "LAOCore/LAOParameters.h"

#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"

#include <algorithm>

namespace lao {

// Every member function is a loop over the LAO rows of the field table (ParameterTable.cxx), the one place
// a field is declared; the enums' names and parsers live there too. The rows reach the parameters inside a
// Settings (a copy: the TFs are small).

void LAOParameters::validate() const {
  const Settings s(*this);
  for (const ParameterField& f : parameterFields())
    if (f.isLAO()) validateRange(f, s);
  for (const ParameterField& f : parameterFields()) // conditions across fields
    if (f.isLAO()) validateRule(f, s);
}

AttributeMap LAOParameters::toAttributes() const {
  const Settings s(*this);
  AttributeMap m;
  m["version"] = std::to_string(Version);
  for (const ParameterField& f : parameterFields())
    if (f.isLAO()) m[f.key] = formatField(f, s);
  return m;
}

LAOParameters LAOParameters::fromAttributes(const AttributeMap& m, const LAOParameters& base) {
  if (const auto v = m.find("version"); v != m.end()) {
    const int version = parseInt(v->second, "LAOParameters version");
    if (version < 1 || version > Version)
      throw Error(cat("LAOParameters version ", version, ": this build reads versions 1 to ", Version));
  }
  Settings s(base);
  for (const ParameterField& f : parameterFields())
    if (const auto v = m.find(f.key); v != m.end() && f.isLAO()) parseField(f, s, v->second);
  s.lao.validate();
  return s.lao;
}

bool LAOParameters::operator==(const LAOParameters& o) const {
  const Settings a(*this), b(o);
  const auto& fields = parameterFields();
  return std::all_of(fields.begin(), fields.end(),
                     [&](const ParameterField& f) { return !f.isLAO() || fieldEquals(f, a, b); });
}

} // namespace lao
