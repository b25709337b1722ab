#include "LAOParameters.h"

#include "Error.h"

#include <cmath>

namespace lao {

namespace {
const char* const kFamilies[] = {"tetrahedron-vertices", "octahedron-vertices", "icosahedron-vertices",
                                 "tetrahedron-faces",    "octahedron-faces",    "icosahedron-faces"};

std::string formatVec(const glm::dvec3& v) {
  return formatDouble(v.x) + " " + formatDouble(v.y) + " " + formatDouble(v.z);
}
glm::dvec3 parseVec(const std::string& s, const char* what) {
  const std::vector<double> v = parseDoubles(s, what);
  if (v.size() != 3) throw Error(cat(what, ": '", s, "' has ", v.size(), " numbers, expected 3"));
  return {v[0], v[1], v[2]};
}
void checkRange(const char* what, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw Error(cat("LAOParameters ", what, " = ", v, ", expected [", lo, ", ", hi, "]"));
}
} // namespace

const char* toString(RayFamily f) {
  return kFamilies[static_cast<int>(f)];
}

RayFamily parseRayFamily(const std::string& s) {
  for (int i = 0; i < 6; ++i)
    if (s == kFamilies[i]) return static_cast<RayFamily>(i);
  throw Error(cat("rayFamily '", s, "': expected one of tetrahedron|octahedron|icosahedron-vertices|faces"));
}

const char* toString(ClipMode m) {
  return m == ClipMode::Cropped ? "cropped" : "context";
}

ClipMode parseClipMode(const std::string& s) {
  if (s == "cropped") return ClipMode::Cropped;
  if (s == "context") return ClipMode::Context;
  throw Error(cat("clipMode '", s, "': expected cropped or context"));
}

void LAOParameters::validate() const {
  checkRange("radius (mm)", radius, 1e-3, 1e4);
  checkRange("offset (mm)", offset, 0.0, radius * 0.999);
  checkRange("stepFactor", stepFactor, 0.01, 4.0);
  checkRange("opacityUnitDistance (mm)", opacityUnitDistance, 0.0, 1e4);
  checkRange("subdivision", subdivision, 0, 4);
  checkRange("weightBias", weightBias, 0.0, 0.999);
  if (weightBias > 0.0 && glm::length(weightDirection) < 1e-9)
    throw Error("LAOParameters weightDirection is zero: expected a non-zero vector when weightBias > 0");
  emission.color.validate("LAOParameters emissionColor");
  emission.strength.validate("LAOParameters emissionStrength", 0.0, 1e3);
  checkRange("emissionGain", emission.gain, 0.0, 1e3);
  if (emission.enabled && (emission.color.points.empty() || emission.strength.points.empty()))
    throw Error("LAOParameters emission is enabled but emissionColor or emissionStrength has no points");
  absorption.opacity.validate("LAOParameters absorptionOpacity", 0.0, 1.0);
  if (absorption.enabled && absorption.opacity.points.empty())
    throw Error("LAOParameters absorption is enabled but absorptionOpacity has no points");
  for (std::size_t i = 0; i < clipPlanes.size(); ++i)
    if (glm::length(clipPlanes[i].normal) < 1e-9)
      throw Error(cat("LAOParameters clip plane ", i, " has a zero normal"));
}

AttributeMap LAOParameters::toAttributes() const {
  AttributeMap m;
  m["version"] = std::to_string(Version);
  m["radius"] = formatDouble(radius);
  m["offset"] = formatDouble(offset);
  m["stepFactor"] = formatDouble(stepFactor);
  m["opacityUnitDistance"] = formatDouble(opacityUnitDistance);
  m["rayFamily"] = toString(rayFamily);
  m["subdivision"] = std::to_string(subdivision);
  m["weightDirection"] = formatVec(weightDirection);
  m["weightBias"] = formatDouble(weightBias);
  m["emissionEnabled"] = emission.enabled ? "1" : "0";
  m["emissionColor"] = formatColorFunction(emission.color);
  m["emissionStrength"] = formatScalarFunction(emission.strength);
  m["emissionGain"] = formatDouble(emission.gain);
  m["absorptionEnabled"] = absorption.enabled ? "1" : "0";
  m["absorptionOpacity"] = formatScalarFunction(absorption.opacity);
  // Same counted form as the TF strings: count of doubles, then ox oy oz nx ny nz per plane.
  std::string planes = std::to_string(clipPlanes.size() * 6);
  for (const ClipPlane& p : clipPlanes) planes += " " + formatVec(p.origin) + " " + formatVec(p.normal);
  m["clipPlanes"] = planes;
  m["clipMode"] = toString(clipMode);
  return m;
}

LAOParameters LAOParameters::fromAttributes(const AttributeMap& m) {
  LAOParameters p;
  auto get = [&](const char* k) -> const std::string* {
    const auto it = m.find(k);
    return it == m.end() ? nullptr : &it->second;
  };
  if (auto v = get("version")) {
    const int version = parseInt(*v, "LAOParameters version");
    if (version < 1 || version > Version)
      throw Error(cat("LAOParameters version ", version, ": this build reads versions 1 to ", Version));
  }
  if (auto v = get("radius")) p.radius = parseDouble(*v, "LAOParameters radius");
  if (auto v = get("offset")) p.offset = parseDouble(*v, "LAOParameters offset");
  if (auto v = get("stepFactor")) p.stepFactor = parseDouble(*v, "LAOParameters stepFactor");
  if (auto v = get("opacityUnitDistance"))
    p.opacityUnitDistance = parseDouble(*v, "LAOParameters opacityUnitDistance");
  if (auto v = get("rayFamily")) p.rayFamily = parseRayFamily(*v);
  if (auto v = get("subdivision")) p.subdivision = parseInt(*v, "LAOParameters subdivision");
  if (auto v = get("weightDirection")) p.weightDirection = parseVec(*v, "LAOParameters weightDirection");
  if (auto v = get("weightBias")) p.weightBias = parseDouble(*v, "LAOParameters weightBias");
  if (auto v = get("emissionEnabled")) p.emission.enabled = parseBool(*v, "LAOParameters emissionEnabled");
  if (auto v = get("emissionColor")) p.emission.color = parseColorFunction(*v, "LAOParameters emissionColor");
  if (auto v = get("emissionStrength"))
    p.emission.strength = parseScalarFunction(*v, "LAOParameters emissionStrength");
  if (auto v = get("emissionGain")) p.emission.gain = parseDouble(*v, "LAOParameters emissionGain");
  if (auto v = get("absorptionEnabled"))
    p.absorption.enabled = parseBool(*v, "LAOParameters absorptionEnabled");
  if (auto v = get("absorptionOpacity"))
    p.absorption.opacity = parseScalarFunction(*v, "LAOParameters absorptionOpacity");
  if (auto v = get("clipPlanes")) {
    const std::vector<double> d = parseDoubles(*v, "LAOParameters clipPlanes");
    if (d.empty() || d[0] != std::floor(d[0]) || d[0] < 0 || static_cast<std::size_t>(d[0]) % 6 != 0 ||
        static_cast<std::size_t>(d[0]) != d.size() - 1)
      throw Error(cat("LAOParameters clipPlanes '", *v,
                      "': expected '<count> ox oy oz nx ny nz ...' with count = 6 x planes"));
    for (std::size_t i = 1; i + 5 < d.size(); i += 6)
      p.clipPlanes.push_back({{d[i], d[i + 1], d[i + 2]}, {d[i + 3], d[i + 4], d[i + 5]}});
  }
  if (auto v = get("clipMode")) p.clipMode = parseClipMode(*v);
  p.validate();
  return p;
}

bool LAOParameters::operator==(const LAOParameters& o) const {
  return radius == o.radius && offset == o.offset && stepFactor == o.stepFactor &&
         opacityUnitDistance == o.opacityUnitDistance && rayFamily == o.rayFamily &&
         subdivision == o.subdivision && weightDirection == o.weightDirection && weightBias == o.weightBias &&
         emission == o.emission && absorption == o.absorption && clipPlanes == o.clipPlanes &&
         clipMode == o.clipMode;
}

} // namespace lao
