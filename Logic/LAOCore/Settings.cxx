#include "LAOCore/Settings.h"

#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"

#include <algorithm>
#include <unistd.h>

namespace lao {

bool LODOptions::operator==(const LODOptions& o) const {
  return mode == o.mode && settings.budgetBytes == o.settings.budgetBytes &&
         settings.minLevel == o.settings.minLevel && settings.maxLevel == o.settings.maxLevel &&
         settings.emptyLevel == o.settings.emptyLevel && light.contrast == o.light.contrast;
}

std::size_t Settings::memoryLimitBytes() const {
  if (maxMemoryMB > 0.0) return static_cast<std::size_t>(maxMemoryMB * 1048576.0);
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::size_t(4) << 30; // unknown: the CLI's former default
  return static_cast<std::size_t>(double(pages) * double(page) * kAutoMemoryShare);
}

LODOptions Settings::lod() const {
  LODOptions o;
  o.mode = lodMode;
  o.settings.budgetBytes = static_cast<std::size_t>(lodBudgetMB * 1048576.0);
  o.light.contrast = lightLOD < 0.0 ? -1.0 : lightLOD;
  return o;
}

void Settings::setLOD(const LODOptions& o) {
  lodMode = o.mode;
  const Range budget = parameterField("multiresolutionBudgetMB").range;
  lodBudgetMB = o.settings.budgetBytes == 0 ? budget.hi : o.settings.budgetBytes / 1048576.0;
  lightLOD = o.light.on() ? o.light.contrast : -1.0;
}

RenderSettings Settings::render(RenderSettings base) const {
  base.shading = shading;
  base.stepFactor = renderStep;
  base.exposure = exposure;
  base.emission = renderEmission;
  base.quadraticLight = lightRead == LightRead::Quadratic;
  base.jitter = jitter;
  return base;
}

void Settings::setRender(const RenderSettings& rs) {
  shading = rs.shading;
  renderStep = rs.stepFactor;
  exposure = rs.exposure;
  renderEmission = rs.emission;
  lightRead = rs.quadraticLight ? LightRead::Quadratic : LightRead::Linear;
  jitter = rs.jitter;
}

// Every member function is a loop over the field table (ParameterTable.cxx).
void Settings::validate() const {
  for (const ParameterField& f : parameterFields()) validateRange(f, *this);
  for (const ParameterField& f : parameterFields()) validateRule(f, *this); // conditions across fields
}

AttributeMap Settings::toAttributes() const {
  AttributeMap m;
  m["version"] = std::to_string(LAOParameters::Version);
  for (const ParameterField& f : parameterFields()) m[f.key] = formatField(f, *this);
  return m;
}

Settings Settings::fromAttributes(const AttributeMap& m, const Settings& base) {
  Settings s = base;
  s.lao = LAOParameters::fromAttributes(m, base.lao); // its version check and its rows
  for (const ParameterField& f : parameterFields())
    if (const auto v = m.find(f.key); v != m.end() && !f.isLAO()) parseField(f, s, v->second);
  s.validate();
  return s;
}

bool Settings::operator==(const Settings& o) const {
  const auto& fields = parameterFields();
  return std::all_of(fields.begin(), fields.end(),
                     [&](const ParameterField& f) { return fieldEquals(f, *this, o); });
}

} // namespace lao
