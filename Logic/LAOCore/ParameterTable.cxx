#include "LAOCore/ParameterTable.h"

#include "LAOCore/Error.h"

#include <cmath>
#include <cstdio>

namespace lao {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

const char* const kRayFamilies[] = {"tetrahedron-vertices", "octahedron-vertices", "icosahedron-vertices",
                                    "tetrahedron-faces",    "octahedron-faces",    "icosahedron-faces"};
const char* const kClipModes[] = {"cropped", "context"};
const char* const kLODModes[] = {"full", "auto"};
const char* const kEngines[] = {"auto", "cpu", "gl"};
const char* const kShadings[] = {"none", "lao", "phong", "lao+phong"}; // indexed by Shading's value
const char* const kLightReads[] = {"quadratic", "linear"};
const char* const kProjections[] = {"orthographic", "perspective"};
static_assert(static_cast<int>(Shading::None) == 0 && static_cast<int>(Shading::LAOPhong) == 3,
              "kShadings is indexed by Shading's value");

// A reference to one member: LAO_FIELD(double, emission.gain), SETTING(double, exposure).
#define LAO_FIELD(T, member) +[](Settings& s) -> T& { return s.lao.member; }
#define SETTING(T, member) +[](Settings& s) -> T& { return s.member; }
// An enum member through its index.
#define ENUM_FIELD(E, member, names)                                                                         \
  EnumRef {                                                                                                  \
    +[](const Settings& s) { return static_cast<int>(s.member); },                                           \
        +[](Settings& s, int v) { s.member = static_cast<E>(v); }, names,                                    \
        static_cast<int>(sizeof(names) / sizeof(names[0]))                                                   \
  }

const char* emissionNeedsPoints(const Settings& s) {
  const EmissionTF& e = s.lao.emission;
  return e.enabled && (e.color.points.empty() || e.strength.points.empty())
             ? "0 (off) while emissionColor or emissionStrength has no points"
             : nullptr;
}
const char* absorptionNeedsPoints(const Settings& s) {
  return s.lao.absorption.enabled && s.lao.absorption.opacity.points.empty()
             ? "0 (off) while absorptionOpacity has no points"
             : nullptr;
}
const char* directionNeedsLength(const Settings& s) {
  return s.lao.weightBias > 0.0 && glm::length(s.lao.weightDirection) < 1e-9
             ? "a non-zero vector when weightBias > 0"
             : nullptr;
}
// Pipeline::setLOD's and setEngine's combination rules.
const char* lightLODNeedsAutoCPU(const Settings& s) {
  if (s.lightLOD < 0.0) return nullptr;
  if (s.lodMode != LODMode::Auto)
    return "off unless multiresolution is auto (it interpolates in 16^3 blocks)";
  if (s.engine == Engine::GL) return "off with engine gl (light LOD runs on the CPU engine only)";
  return nullptr;
}

// field(key, JSON path, member, range, unit, help[, CLI option]) and the modifiers that set the other
// columns.
ParameterField field(const char* key, const char* json, FieldSlot slot, Range range, const char* unit,
                     const char* help, const char* cli = nullptr) {
  ParameterField f{
      key, json, slot, range, unit, help, cli, nullptr, 1.0, nullptr, FieldGroup::LAO, Invalidation::LAO,
      {},  {}};
  const FieldKind k = f.kind();
  f.widget.kind = k == FieldKind::Enum                                  ? WidgetKind::Combo
                  : k == FieldKind::Bool                                ? WidgetKind::Check
                  : k == FieldKind::ScalarTF || k == FieldKind::ColorTF ? WidgetKind::Editor
                  : k == FieldKind::Double || k == FieldKind::Int       ? WidgetKind::Spin
                                                                        : WidgetKind::Composite;
  return f;
}
// A row whose change re-lights only the points it can reach (LightRegion.h): the TFs and the clip planes.
ParameterField relights(ParameterField f) {
  f.invalidates = Invalidation::Region;
  return f;
}
ParameterField upTo(const char* other, double scale, ParameterField f) { // upper end: scale x other
  f.hiField = other;
  f.hiScale = scale;
  return f;
}
ParameterField withRule(const char* (*rule)(const Settings&), ParameterField f) {
  f.rule = rule;
  return f;
}
// The panel's label, and for spin boxes the arrow step and decimals.
ParameterField shown(const char* label, double step, int decimals, ParameterField f) {
  f.widget.label = label;
  f.widget.step = step;
  f.widget.decimals = decimals;
  return f;
}
ParameterField composite(const char* label, ParameterField f) {
  f.widget.kind = WidgetKind::Composite;
  f.widget.label = label;
  return f;
}
ParameterField in(FieldGroup g, Invalidation level, ParameterField f) {
  f.group = g;
  f.invalidates = level;
  return f;
}
ParameterField onlyIn(unsigned frontEnds, ParameterField f) {
  f.frontEnds = frontEnds;
  return f;
}
ParameterField special(const char* name, double value, ParameterField f) {
  f.special = {name, value};
  return f;
}

using G = FieldGroup;
using I = Invalidation;

std::deque<ParameterField> laoRows() {
  return {
      // ---- LAO parameters (LAOParameters.h; each a LAO restart, the TFs also an LOD reselect when they
      // change what is significant: Pipeline::setParameters) ----
      shown("Radius", 1.0, 3,
            field("radius", "radius", LAO_FIELD(double, radius), {1e-3, 1e4}, "mm",
                  "LAO sphere radius R: how far occluding tissue is seen (Eq. 3)", "--radius")),
      shown("Offset", 0.1, 3,
            upTo("radius", 0.999,
                 field("offset", "offset", LAO_FIELD(double, offset), {0.0, kInf}, "mm",
                       "ray start a: skips the sample's own neighbourhood, against self-occlusion (Eq. 3)",
                       "--offset"))),
      shown("LAO step", 0.05, 2,
            field("stepFactor", "stepFactor", LAO_FIELD(double, stepFactor), {0.01, 4.0}, "",
                  "LAO base step as a fraction of the smallest voxel spacing (Sec. 4.2)")),
      shown("Opacity unit", 0.1, 2,
            field("opacityUnitDistance", "opacityUnitDistance", LAO_FIELD(double, opacityUnitDistance),
                  {0.0, 1e4}, "mm",
                  "length the TF opacities refer to (Delta_0); 0 = the smallest voxel spacing")),
      shown("Rays", 0, 0,
            field("rayFamily", "rayFamily", ENUM_FIELD(RayFamily, lao.rayFamily, kRayFamilies), {}, "",
                  "ray directions: vertices or face centres of a subdivided polyhedron", "--rays")),
      shown("Rays", 1, 0,
            field("subdivision", "subdivision", LAO_FIELD(int, subdivision), {0, 4}, "",
                  "subdivisions of the ray polyhedron (icosahedron-faces: 0 = 20 rays, 1 = 80)", "--rays")),
      composite("Directional",
                withRule(directionNeedsLength,
                         field("weightDirection", "weightDirection", LAO_FIELD(glm::dvec3, weightDirection),
                               {0.0, kInf}, "", "direction the light comes from, LPS (+z superior; Eq. 7)"))),
      shown("Directional", 0.05, 3,
            field("weightBias", "weightBias", LAO_FIELD(double, weightBias), {0.0, 0.999}, "",
                  "directional weights 1 + bias x cos(angle to weightDirection); 0 = uniform ambient light "
                  "(Eq. 7)")),
      relights(shown(
          "Enabled", 0, 0,
          withRule(emissionNeedsPoints,
                   field("emissionEnabled", "emission.enabled", LAO_FIELD(bool, emission.enabled), {}, "",
                         "emission TF on: chosen tissue glows and lights its surroundings (Eq. 8)")))),
      relights(field("emissionColor", "emission.color", LAO_FIELD(ColorFunction, emission.color), {0.0, 1.0},
                     "", "emission color over HU")),
      relights(field("emissionStrength", "emission.strength", LAO_FIELD(ScalarFunction, emission.strength),
                     {0.0, 1e3}, "",
                     "emission strength over HU, relative to the volumetric light 1/(R - a)")),
      relights(shown("Gain", 0.1, 2,
                     field("emissionGain", "emission.gain", LAO_FIELD(double, emission.gain), {0.0, 1e3}, "",
                           "gain on the emission strength: c_E = gain x strength(HU) x colour(HU) (Eq. 8)"))),
      relights(shown(
          "Enabled", 0, 0,
          withRule(
              absorptionNeedsPoints,
              field("absorptionEnabled", "absorption.enabled", LAO_FIELD(bool, absorption.enabled), {}, "",
                    "absorption TF on: its opacities replace the main TF's inside the LAO pass (Eq. 6)")))),
      relights(field("absorptionOpacity", "absorption.opacity", LAO_FIELD(ScalarFunction, absorption.opacity),
                     {0.0, 1.0}, "",
                     "opacity over HU inside the LAO pass, per opacityUnitDistance like the main TF")),
      relights(composite(
          "Clip planes",
          field("clipPlanes", "clipPlanes", LAO_FIELD(std::vector<ClipPlane>, clipPlanes), {1e-9, kInf}, "mm",
                "clip planes, each keeping the half-space dot(p - origin, normal) >= 0 (LPS mm)", "--clip"))),
      relights(
          shown("Clipping", 0, 0,
                field("clipMode", "clipMode", ENUM_FIELD(ClipMode, lao.clipMode, kClipModes), {}, "",
                      "cropped: removed tissue casts no shadow; context: it still does (cut faces keep its "
                      "occlusion)",
                      "--clip-mode"))),

  };
}

std::deque<ParameterField> settingRows() {
  return {
      // ---- multiresolution and engine ----
      in(G::LOD, I::LOD,
         shown("Level of detail", 0, 0,
               field("multiresolution", "lod.mode", ENUM_FIELD(LODMode, lodMode, kLODModes), {}, "",
                     "full = the full-resolution reference path; auto = 16^3 blocks at levels the TF chooses "
                     "under the budget, packed into one atlas (interblock interpolation, adaptive steps, "
                     "empty blocks skipped)",
                     "--lod"))),
      in(G::LOD, I::LOD,
         shown("Budget", 16, 0,
               field("multiresolutionBudgetMB", "lod.budgetMB", SETTING(double, lodBudgetMB), {1, 1 << 20},
                     "MB", "memory for the packed CT and light atlases with auto multiresolution",
                     "--budget"))),
      in(G::LOD, I::LOD,
         special(
             "off", -1.0,
             withRule(lightLODNeedsAutoCPU,
                      shown("Light LOD", 0.05, 2,
                            field("lightLOD", "lod.light", SETTING(double, lightLOD), {0.0, 1.0}, "",
                                  "CPU engine with auto multiresolution: trace the light on every second "
                                  "voxel and interpolate it in 16^3 blocks whose LAO opacity varies by at "
                                  "most this contrast (points traced and error: BENCHMARKS.md, "
                                  "\"Multiresolution vs full resolution\")",
                                  "--light-lod"))))),
      in(G::Engine, I::Engine,
         shown(
             "Compute on", 0, 0,
             field(
                 "engine", "engine", ENUM_FIELD(Engine, engine, kEngines), {}, "",
                 "engine of the LAO pass and the ray casting: gl = OpenGL 4.3 compute shaders on a headless "
                 "EGL context; cpu = the multithreaded CPU engine; auto = gl unless the capability check "
                 "fails or the OpenGL is a software rasterizer, where cpu is faster",
                 "--backend"))),
      in(G::Input, I::Data,
         special(
             "auto", 0,
             shown("Slice subdivision", 1, 0,
                   field("sliceSubdivision", "sliceSubdivision", SETTING(int, sliceSubdivision), {1, 4}, "",
                         "linear slices put between every two for the LAO light: auto = the slice spacing "
                         "over the in-plane spacing, rounded (1 below 1.5, at most 4), 1 = off (thick "
                         "slices then show stripes at the slice period; docs/METHOD.md)",
                         "--slice-subdivision")))),
      in(G::Input, I::Data,
         special("auto", 0,
                 shown("Memory limit", 256, 0,
                       field("maxMemoryMB", "maxMemoryMB", SETTING(double, maxMemoryMB), {1, 1 << 20}, "MB",
                             "refuse, before reading, a volume whose run would need more memory than this, "
                             "and keep the caches within it: auto = half the physical memory",
                             "--max-memory")))),

      // ---- rendering (RenderSettings; the 3D Slicer view takes its sample distance from Slicer's quality)
      // --
      in(G::Render, I::Render,
         shown("Shading", 0, 0,
               field("shading", "render.shading", ENUM_FIELD(Shading, shading, kShadings), {}, "",
                     "lao = LAO as the ambient term, phong = gradient shading, lao+phong = LAO with the "
                     "normalised diffuse term; the same on every renderer",
                     "--shading"))),
      in(G::Render, I::Render,
         onlyIn(kCLI | kViewer,
                shown("Sample step", 0.05, 2,
                      field("renderStepFactor", "render.stepFactor", SETTING(double, renderStep), {0.01, 4.0},
                            "", "render sample distance as a fraction of the smallest voxel spacing",
                            "--step")))),
      in(G::Render, I::Render,
         shown("Exposure", 0.1, 2,
               field("exposure", "render.exposure", SETTING(double, exposure), {0.0, 100.0, true}, "",
                     "scale of the LAO incident light (2: open flat surfaces show their TF color)",
                     "--exposure"))),
      in(G::Render, I::Render,
         shown("Emission in render", 0, 0,
               field("renderEmission", "render.emission", SETTING(bool, renderEmission), {}, "",
                     "add the emission TF in the rendering pass too (Eq. 8, the full effect)",
                     "--no-emission"))),
      in(G::Render, I::Render,
         shown("Light read", 0, 0,
               field("lightRead", "render.lightRead", ENUM_FIELD(LightRead, lightRead, kLightReads), {}, "",
                     "how a sample reads the light grid: quadratic = the mean of 8 trilinear reads at +-1/2 "
                     "voxel (about 3x weaker rings and slice stripes), linear = one trilinear read",
                     "--light-read"))),
      in(G::Render, I::Render,
         shown("Jitter", 0, 0,
               field("jitter", "render.jitter", SETTING(bool, jitter), {}, "",
                     "start each pixel's samples a hashed fraction of a step along its ray (fine noise "
                     "instead of wood-grain rings on surfaces)",
                     "--no-jitter"))),
      in(G::Render, I::Render,
         onlyIn(kCLI, shown("Projection", 0, 0,
                            field("projection", "render.projection",
                                  ENUM_FIELD(Projection, projection, kProjections), {}, "",
                                  "the camera's projection", "--projection")))),
  };
}

std::deque<ParameterField> makeTable() {
  std::deque<ParameterField> rows = laoRows();
  for (ParameterField& f : settingRows()) rows.push_back(f);
  return rows;
}

std::deque<ParameterField>& table() {
  static std::deque<ParameterField> fields = makeTable();
  return fields;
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

const std::deque<ParameterField>& parameterFields() {
  return table();
}

const ParameterField* findParameterField(const std::string& key) {
  for (const ParameterField& f : parameterFields())
    if (key == f.key) return &f;
  return nullptr;
}

const ParameterField& parameterField(const std::string& key) {
  if (const ParameterField* f = findParameterField(key)) return *f;
  throw Error(cat("Settings has no field '", key, "'"));
}

void addParameterField(const ParameterField& f) {
  if (findParameterField(f.key)) throw Error(cat("Settings already has a field '", f.key, "'"));
  table().push_back(f);
}

void removeParameterField(const std::string& key) {
  if (table().empty() || key != table().back().key)
    throw Error(cat("Settings: '", key, "' is not the last row added"));
  table().pop_back();
}

const char* ownerName(const ParameterField& f) {
  return f.isLAO() ? "LAOParameters" : "Settings";
}

const char* toString(Invalidation level) {
  const char* const names[] = {"render", "region", "LAO", "LOD", "engine", "data"};
  return names[static_cast<int>(level)];
}

double numericValue(const ParameterField& f, const Settings& p) {
  Settings& q = const_cast<Settings&>(p); // the accessors only take a reference
  return std::visit(Overloaded{
                        [&](FieldRef<double> r) { return r(q); },
                        [&](FieldRef<int> r) { return static_cast<double>(r(q)); },
                        [&](FieldRef<bool> r) { return r(q) ? 1.0 : 0.0; },
                        [&](const EnumRef& e) { return static_cast<double>(e.get(p)); },
                        [&](auto) -> double { throw Error(cat(f.key, " has no single number")); },
                    },
                    f.slot);
}

void setNumericValue(const ParameterField& f, Settings& p, double v) {
  std::visit(Overloaded{
                 [&](FieldRef<double> r) { r(p) = v; },
                 [&](FieldRef<int> r) { r(p) = static_cast<int>(std::lround(v)); },
                 [&](FieldRef<bool> r) { r(p) = v != 0.0; },
                 [&](const EnumRef& e) {
                   const long i = std::lround(v);
                   if (!(i >= 0 && i < e.count))
                     throw Error(
                         cat(f.key, " = ", formatDouble(v), ": expected an index in [0, ", e.count - 1, "]"));
                   e.set(p, static_cast<int>(i));
                 },
                 [&](auto) { throw Error(cat(f.key, " has no single number")); },
             },
             f.slot);
}

std::string enumName(const ParameterField& f, const Settings& p) {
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

void setEnumName(const ParameterField& f, Settings& p, const std::string& name) {
  const int i = enumIndex(f, name);
  if (i < 0) throw Error(cat(f.key, " '", name, "': expected ", enumChoices(f)));
  enumRef(f).set(p, i);
}

Range fieldRange(const ParameterField& f, const Settings& p) {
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
  if (*f.unit) s += cat(" ", f.unit);
  return f.special.name ? cat(s, " or ", f.special.name) : s;
}

std::string fieldLabel(const ParameterField& f, int element) {
  return cat(f.key, element >= 0 ? cat("[", element, "]") : "", *f.unit ? cat(" (", f.unit, ")") : "");
}

std::optional<FieldProblem> rangeProblem(const ParameterField& f, const Settings& p) {
  Settings& q = const_cast<Settings&>(p); // the accessors only take a reference
  const Range r = fieldRange(f, p);
  auto outside = [&](double v, std::string text, int element = -1) -> std::optional<FieldProblem> {
    if (r.contains(v) || f.isSpecial(v)) return std::nullopt;
    return FieldProblem{element, std::move(text),
                        f.special.name ? cat(r.text(), " or ", f.special.name) : r.text()};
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

std::optional<FieldProblem> ruleProblem(const ParameterField& f, const Settings& p) {
  const char* expected = f.rule ? f.rule(p) : nullptr;
  if (!expected) return std::nullopt;
  return FieldProblem{-1, formatField(f, p), expected};
}

namespace {
[[noreturn]] void fail(const ParameterField& f, const FieldProblem& pr) {
  throw Error(cat(ownerName(f), " ", fieldLabel(f, pr.element), " = ", pr.value, ", expected ", pr.expected));
}
} // namespace

void validateRange(const ParameterField& f, const Settings& p) {
  const std::string what = cat(ownerName(f), " ", f.key);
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

void validateRule(const ParameterField& f, const Settings& p) {
  if (const auto pr = ruleProblem(f, p)) fail(f, *pr);
}

std::string formatField(const ParameterField& f, const Settings& p) {
  Settings& q = const_cast<Settings&>(p); // the accessors only take a reference
  if ((f.kind() == FieldKind::Double || f.kind() == FieldKind::Int) && f.isSpecial(numericValue(f, p)))
    return f.special.name;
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

void parseField(const ParameterField& f, Settings& p, const std::string& text) {
  const std::string what = cat(ownerName(f), " ", f.key);
  if (f.special.name && text == f.special.name) return setNumericValue(f, p, f.special.value);
  std::visit(Overloaded{
                 [&](FieldRef<double> r) { r(p) = parseDouble(text, what.c_str()); },
                 [&](FieldRef<int> r) { r(p) = parseInt(text, what.c_str()); },
                 [&](FieldRef<bool> r) { r(p) = parseBool(text, what.c_str()); },
                 [&](const EnumRef&) {
                   try {
                     setEnumName(f, p, text);
                   } catch (const Error& e) {
                     throw Error(cat(ownerName(f), " ", e.what()));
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

bool fieldEquals(const ParameterField& f, const Settings& a, const Settings& b) {
  Settings& x = const_cast<Settings&>(a); // the accessors only take a reference
  Settings& y = const_cast<Settings&>(b);
  return std::visit(Overloaded{
                        [&](const EnumRef& e) { return e.get(a) == e.get(b); },
                        [&](auto r) { return r(x) == r(y); },
                    },
                    f.slot);
}

// ---- the LAO rows on a bare LAOParameters ----
std::string formatField(const ParameterField& f, const LAOParameters& p) {
  return formatField(f, Settings(p));
}
void parseField(const ParameterField& f, LAOParameters& p, const std::string& text) {
  Settings s(p);
  parseField(f, s, text);
  p = s.lao;
}
std::optional<FieldProblem> rangeProblem(const ParameterField& f, const LAOParameters& p) {
  return rangeProblem(f, Settings(p));
}
Range fieldRange(const ParameterField& f, const LAOParameters& p) {
  return fieldRange(f, Settings(p));
}

std::string fieldHelp(const ParameterField& f) {
  Settings defaults;
  std::string d = f.kind() == FieldKind::ScalarTF || f.kind() == FieldKind::ColorTF ||
                          f.kind() == FieldKind::ClipPlanes || f.kind() == FieldKind::Vec3
                      ? std::string()
                      : formatField(f, defaults);
  if (f.kind() == FieldKind::Bool) d = d == "1" ? "on" : "off";
  return cat(f.help, "; ", rangeText(f), d.empty() ? "" : cat(" (default ", d, ")"));
}

// The enums' names live in the table; these are the by-type conveniences the headers declare.
namespace {
template <typename E> E parsed(const char* key, const std::string& name, E Settings::*member) {
  Settings s;
  setEnumName(parameterField(key), s, name);
  return s.*member;
}
} // namespace
const char* toString(RayFamily f) {
  return kRayFamilies[static_cast<int>(f)];
}
RayFamily parseRayFamily(const std::string& s) {
  Settings p;
  setEnumName(parameterField("rayFamily"), p, s);
  return p.lao.rayFamily;
}
const char* toString(ClipMode m) {
  return kClipModes[static_cast<int>(m)];
}
ClipMode parseClipMode(const std::string& s) {
  Settings p;
  setEnumName(parameterField("clipMode"), p, s);
  return p.lao.clipMode;
}
const char* toString(Engine e) {
  return kEngines[static_cast<int>(e)];
}
Engine parseEngine(const std::string& s) {
  return parsed("engine", s, &Settings::engine);
}
const char* toString(Shading s) {
  return kShadings[static_cast<int>(s)];
}
Shading parseShading(const std::string& s) {
  return parsed("shading", s, &Settings::shading);
}

} // namespace lao
