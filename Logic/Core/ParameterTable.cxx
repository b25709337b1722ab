#include "ParameterTable.h"

#include "Error.h"

#include <cmath>
#include <cstdio>

namespace lao {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

const char* const kRayFamilies[] = {"tetrahedron-vertices", "octahedron-vertices", "icosahedron-vertices",
                                    "tetrahedron-faces",    "octahedron-faces",    "icosahedron-faces"};
const char* const kClipModes[] = {"cropped", "context"};

// A reference to one member: LAO_FIELD(double, emission.gain).
#define LAO_FIELD(T, member) +[](LAOParameters& p) -> T& { return p.member; }

const char* emissionNeedsPoints(const LAOParameters& p) {
  return p.emission.enabled && (p.emission.color.points.empty() || p.emission.strength.points.empty())
             ? "0 (off) while emissionColor or emissionStrength has no points"
             : nullptr;
}
const char* absorptionNeedsPoints(const LAOParameters& p) {
  return p.absorption.enabled && p.absorption.opacity.points.empty()
             ? "0 (off) while absorptionOpacity has no points"
             : nullptr;
}
const char* directionNeedsLength(const LAOParameters& p) {
  return p.weightBias > 0.0 && glm::length(p.weightDirection) < 1e-9 ? "a non-zero vector when weightBias > 0"
                                                                     : nullptr;
}

ParameterField field(const char* key, const char* json, FieldSlot slot, Range range, const char* unit,
                     const char* help, const char* cli = nullptr) {
  return {key, json, slot, range, unit, help, cli};
}
ParameterField upTo(const char* other, double scale, ParameterField f) { // upper end: scale x other
  f.hiField = other;
  f.hiScale = scale;
  return f;
}
ParameterField withRule(const char* (*rule)(const LAOParameters&), ParameterField f) {
  f.rule = rule;
  return f;
}

std::vector<ParameterField> makeTable() {
  const EnumRef rayFamily{+[](const LAOParameters& p) { return static_cast<int>(p.rayFamily); },
                          +[](LAOParameters& p, int v) { p.rayFamily = static_cast<RayFamily>(v); },
                          kRayFamilies, 6};
  const EnumRef clipMode{+[](const LAOParameters& p) { return static_cast<int>(p.clipMode); },
                         +[](LAOParameters& p, int v) { p.clipMode = static_cast<ClipMode>(v); }, kClipModes,
                         2};
  // field(attribute key, JSON path, member, range, unit, help[, CLI option])
  return {
      field("radius", "radius", LAO_FIELD(double, radius), {1e-3, 1e4}, "mm",
            "LAO sphere radius R: how far occluding tissue is seen (Eq. 3)", "--radius"),
      upTo("radius", 0.999,
           field("offset", "offset", LAO_FIELD(double, offset), {0.0, kInf}, "mm",
                 "ray start a: skips the sample's own neighbourhood, against self-occlusion (Eq. 3)",
                 "--offset")),
      field("stepFactor", "stepFactor", LAO_FIELD(double, stepFactor), {0.01, 4.0}, "",
            "LAO base step as a fraction of the smallest voxel spacing (Sec. 4.2)"),
      field("opacityUnitDistance", "opacityUnitDistance", LAO_FIELD(double, opacityUnitDistance), {0.0, 1e4},
            "mm", "length the TF opacities refer to (Delta_0); 0 = the smallest voxel spacing"),
      field("rayFamily", "rayFamily", rayFamily, {}, "",
            "ray directions: vertices or face centres of a subdivided polyhedron", "--rays"),
      field("subdivision", "subdivision", LAO_FIELD(int, subdivision), {0, 4}, "",
            "subdivisions of the ray polyhedron (icosahedron-faces: 0 = 20 rays, 1 = 80)", "--rays"),
      withRule(directionNeedsLength,
               field("weightDirection", "weightDirection", LAO_FIELD(glm::dvec3, weightDirection),
                     {0.0, kInf}, "", "direction the light comes from, LPS (+z superior; Eq. 7)")),
      field(
          "weightBias", "weightBias", LAO_FIELD(double, weightBias), {0.0, 0.999}, "",
          "directional weights 1 + bias x cos(angle to weightDirection); 0 = uniform ambient light (Eq. 7)"),
      withRule(emissionNeedsPoints,
               field("emissionEnabled", "emission.enabled", LAO_FIELD(bool, emission.enabled), {}, "",
                     "emission TF on: chosen tissue glows and lights its surroundings (Eq. 8)")),
      field("emissionColor", "emission.color", LAO_FIELD(ColorFunction, emission.color), {0.0, 1.0}, "",
            "emission color over HU"),
      field("emissionStrength", "emission.strength", LAO_FIELD(ScalarFunction, emission.strength), {0.0, 1e3},
            "", "emission strength over HU, relative to the volumetric light 1/(R - a)"),
      field("emissionGain", "emission.gain", LAO_FIELD(double, emission.gain), {0.0, 1e3}, "",
            "gain on the emission strength"),
      withRule(absorptionNeedsPoints,
               field("absorptionEnabled", "absorption.enabled", LAO_FIELD(bool, absorption.enabled), {}, "",
                     "absorption TF on: its opacities replace the main TF's inside the LAO pass (Eq. 6)")),
      field("absorptionOpacity", "absorption.opacity", LAO_FIELD(ScalarFunction, absorption.opacity),
            {0.0, 1.0}, "", "opacity over HU inside the LAO pass, per opacityUnitDistance like the main TF"),
      field("clipPlanes", "clipPlanes", LAO_FIELD(std::vector<ClipPlane>, clipPlanes), {1e-9, kInf}, "mm",
            "clip planes, each keeping the half-space dot(p - origin, normal) >= 0 (LPS mm)", "--clip"),
      field("clipMode", "clipMode", clipMode, {}, "",
            "cropped: removed tissue casts no shadow; context: it still does (cut faces keep its occlusion)",
            "--clip-mode"),
  };
}

std::string formatVec(const glm::dvec3& v) {
  return formatDouble(v.x) + " " + formatDouble(v.y) + " " + formatDouble(v.z);
}
glm::dvec3 parseVec(const std::string& s, const std::string& what) {
  const std::vector<double> v = parseDoubles(s, what.c_str());
  if (v.size() != 3) throw Error(cat(what, ": '", s, "' has ", v.size(), " numbers, expected 3"));
  return {v[0], v[1], v[2]};
}
std::string bound(double v) { // 7 significant digits: 1048576, 9.99 (= 0.999 x 10), 1e-09
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}
const EnumRef& enumRef(const ParameterField& f) {
  return std::get<EnumRef>(f.slot);
}
} // namespace

bool Range::contains(double v) const {
  return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
}

std::string Range::text() const {
  return cat(loOpen || std::isinf(lo) ? "(" : "[", bound(lo), ", ", bound(hi),
             hiOpen || std::isinf(hi) ? ")" : "]");
}

const std::vector<ParameterField>& parameterFields() {
  static const std::vector<ParameterField> fields = makeTable();
  return fields;
}

const ParameterField& parameterField(const std::string& key) {
  for (const ParameterField& f : parameterFields())
    if (key == f.key) return f;
  throw Error(cat("LAOParameters has no field '", key, "'"));
}

std::string enumName(const ParameterField& f, const LAOParameters& p) {
  const EnumRef& e = enumRef(f);
  const int i = e.get(p);
  return i >= 0 && i < e.count ? e.names[i] : cat("#", i);
}

int enumIndex(const ParameterField& f, const std::string& name) {
  const EnumRef& e = enumRef(f);
  for (int i = 0; i < e.count; ++i)
    if (name == e.names[i]) return i;
  return -1;
}

std::string enumChoices(const ParameterField& f) {
  const EnumRef& e = enumRef(f);
  std::string s = e.count > 2 ? "one of " : "";
  for (int i = 0; i < e.count; ++i) s += cat(i == 0 ? "" : (i + 1 == e.count ? " or " : ", "), e.names[i]);
  return s;
}

void setEnumName(const ParameterField& f, LAOParameters& p, const std::string& name) {
  const int i = enumIndex(f, name);
  if (i < 0) throw Error(cat(f.key, " '", name, "': expected ", enumChoices(f)));
  enumRef(f).set(p, i);
}

Range fieldRange(const ParameterField& f, const LAOParameters& p) {
  Range r = f.range;
  if (f.hiField) {
    const double hi = f.hiScale * fieldValue<double>(parameterField(f.hiField), p);
    if (hi < r.hi) r.hi = hi, r.hiOpen = false;
  }
  return r;
}

std::string rangeText(const ParameterField& f) {
  if (f.kind() == FieldKind::Enum) return enumChoices(f);
  if (f.kind() == FieldKind::Bool) return "0 or 1";
  std::string s = f.range.text();
  if (f.hiField)
    s = cat(f.range.loOpen ? "(" : "[", bound(f.range.lo), ", ", f.hiScale, " x ", f.hiField, "]");
  return *f.unit ? cat(s, " ", f.unit) : s;
}

std::string fieldLabel(const ParameterField& f, int element) {
  return cat(f.key, element >= 0 ? cat("[", element, "]") : "", *f.unit ? cat(" (", f.unit, ")") : "");
}

std::optional<FieldProblem> rangeProblem(const ParameterField& f, const LAOParameters& p) {
  LAOParameters& q = const_cast<LAOParameters&>(p); // the accessors only take a reference
  const Range r = fieldRange(f, p);
  auto outside = [&](double v, std::string text, int element = -1) -> std::optional<FieldProblem> {
    if (r.contains(v)) return std::nullopt;
    return FieldProblem{element, std::move(text), r.text()};
  };
  return std::visit(
      Overloaded{
          [&](FieldRef<double> ref) { return outside(ref(q), formatDouble(ref(q))); },
          [&](FieldRef<int> ref) {
            const int v = ref(q);
            return outside(v, std::to_string(v));
          },
          [&](FieldRef<bool>) -> std::optional<FieldProblem> { return std::nullopt; },
          [&](const EnumRef& e) -> std::optional<FieldProblem> {
            const int v = e.get(p);
            if (v >= 0 && v < e.count) return std::nullopt;
            return FieldProblem{-1, std::to_string(v), enumChoices(f)};
          },
          [&](FieldRef<glm::dvec3> ref) {
            const glm::dvec3& v = ref(q);
            return outside(glm::length(v), cat("(", formatVec(v), "), length ", glm::length(v)));
          },
          [&](FieldRef<ScalarFunction>) -> std::optional<FieldProblem> { return std::nullopt; },
          [&](FieldRef<ColorFunction>) -> std::optional<FieldProblem> { return std::nullopt; },
          [&](FieldRef<std::vector<ClipPlane>> ref) -> std::optional<FieldProblem> {
            const std::vector<ClipPlane>& planes = ref(q);
            for (std::size_t i = 0; i < planes.size(); ++i) {
              const double len = glm::length(planes[i].normal);
              if (!r.contains(len))
                return FieldProblem{static_cast<int>(i), cat("normal (", formatVec(planes[i].normal), ")"),
                                    cat("a normal of length in ", r.text())};
            }
            return std::nullopt;
          },
      },
      f.slot);
}

std::optional<FieldProblem> ruleProblem(const ParameterField& f, const LAOParameters& p) {
  const char* expected = f.rule ? f.rule(p) : nullptr;
  if (!expected) return std::nullopt;
  return FieldProblem{-1, formatField(f, p), expected};
}

namespace {
[[noreturn]] void fail(const ParameterField& f, const FieldProblem& pr) {
  throw Error(cat("LAOParameters ", fieldLabel(f, pr.element), " = ", pr.value, ", expected ", pr.expected));
}
} // namespace

void validateRange(const ParameterField& f, const LAOParameters& p) {
  const std::string what = cat("LAOParameters ", f.key);
  switch (f.kind()) {
  case FieldKind::ScalarTF:
    fieldValue<ScalarFunction>(f, p).validate(what.c_str(), f.range.lo, f.range.hi);
    return;
  case FieldKind::ColorTF: {
    const ColorFunction& c = fieldValue<ColorFunction>(f, p);
    for (std::size_t i = 0; i < c.points.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (!f.range.contains(c.points[i].rgb[k]))
          throw Error(cat(what, ": point ", i, " at x=", c.points[i].x, " has color component ",
                          c.points[i].rgb[k], ", expected ", f.range.text()));
    c.validate(what.c_str()); // finite, non-decreasing x
    return;
  }
  default:
    if (const auto pr = rangeProblem(f, p)) fail(f, *pr);
  }
}

void validateRule(const ParameterField& f, const LAOParameters& p) {
  if (const auto pr = ruleProblem(f, p)) fail(f, *pr);
}

std::string formatField(const ParameterField& f, const LAOParameters& p) {
  LAOParameters& q = const_cast<LAOParameters&>(p); // the accessors only take a reference
  return std::visit(Overloaded{
                        [&](FieldRef<double> r) { return formatDouble(r(q)); },
                        [&](FieldRef<int> r) { return std::to_string(r(q)); },
                        [&](FieldRef<bool> r) { return std::string(r(q) ? "1" : "0"); },
                        [&](const EnumRef&) { return enumName(f, p); },
                        [&](FieldRef<glm::dvec3> r) { return formatVec(r(q)); },
                        [&](FieldRef<ScalarFunction> r) { return formatScalarFunction(r(q)); },
                        [&](FieldRef<ColorFunction> r) { return formatColorFunction(r(q)); },
                        [&](FieldRef<std::vector<ClipPlane>> r) {
                          // Same counted form as the TF strings: count of doubles, then ox oy oz nx ny nz.
                          std::string s = std::to_string(r(q).size() * 6);
                          for (const ClipPlane& c : r(q))
                            s += " " + formatVec(c.origin) + " " + formatVec(c.normal);
                          return s;
                        },
                    },
                    f.slot);
}

void parseField(const ParameterField& f, LAOParameters& p, const std::string& text) {
  const std::string what = cat("LAOParameters ", f.key);
  std::visit(Overloaded{
                 [&](FieldRef<double> r) { r(p) = parseDouble(text, what.c_str()); },
                 [&](FieldRef<int> r) { r(p) = parseInt(text, what.c_str()); },
                 [&](FieldRef<bool> r) { r(p) = parseBool(text, what.c_str()); },
                 [&](const EnumRef&) {
                   try {
                     setEnumName(f, p, text);
                   } catch (const Error& e) {
                     throw Error(cat("LAOParameters ", e.what()));
                   }
                 },
                 [&](FieldRef<glm::dvec3> r) { r(p) = parseVec(text, what); },
                 [&](FieldRef<ScalarFunction> r) { r(p) = parseScalarFunction(text, what.c_str()); },
                 [&](FieldRef<ColorFunction> r) { r(p) = parseColorFunction(text, what.c_str()); },
                 [&](FieldRef<std::vector<ClipPlane>> r) {
                   const std::vector<double> d = parseDoubles(text, what.c_str());
                   if (d.empty() || d[0] != std::floor(d[0]) || d[0] < 0 ||
                       static_cast<std::size_t>(d[0]) % 6 != 0 ||
                       static_cast<std::size_t>(d[0]) != d.size() - 1)
                     throw Error(cat(what, " '", text,
                                     "': expected '<count> ox oy oz nx ny nz ...' with count = 6 x planes"));
                   std::vector<ClipPlane> planes;
                   for (std::size_t i = 1; i + 5 < d.size(); i += 6)
                     planes.push_back({{d[i], d[i + 1], d[i + 2]}, {d[i + 3], d[i + 4], d[i + 5]}});
                   r(p) = std::move(planes);
                 },
             },
             f.slot);
}

bool fieldEquals(const ParameterField& f, const LAOParameters& a, const LAOParameters& b) {
  LAOParameters& x = const_cast<LAOParameters&>(a); // the accessors only take a reference
  LAOParameters& y = const_cast<LAOParameters&>(b);
  return std::visit(Overloaded{
                        [&](const EnumRef& e) { return e.get(a) == e.get(b); },
                        [&](auto r) { return r(x) == r(y); },
                    },
                    f.slot);
}

// The enums' names live in the table; these are the by-type conveniences LAOParameters.h declares.
const char* toString(RayFamily f) {
  return kRayFamilies[static_cast<int>(f)];
}

RayFamily parseRayFamily(const std::string& s) {
  LAOParameters p;
  setEnumName(parameterField("rayFamily"), p, s);
  return p.rayFamily;
}

const char* toString(ClipMode m) {
  return kClipModes[static_cast<int>(m)];
}

ClipMode parseClipMode(const std::string& s) {
  LAOParameters p;
  setEnumName(parameterField("clipMode"), p, s);
  return p.clipMode;
}

} // namespace lao
