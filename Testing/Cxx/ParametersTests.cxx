// Transfer-function strings (Slicer's vtkMRMLVolumePropertyNode format), LAOParameters attributes and the
// field table every LAOParameters operation loops over (ParameterTable.h).
#include "LAOCore/Error.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/ParameterTable.h"
#include "LAOCore/VolumeProperty.h"

#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

// The JSON form lives in LAOIO (Logic/LAOIO/Presets.cxx); its round trip runs where this suite can see it.
#if __has_include("LAOIO/Presets.h")
#include "LAOIO/Presets.h"
#define LAO_TEST_JSON 1
#endif

using namespace lao;

namespace {
// Every field set away from its default, so a field dropped by toAttributes() or fromAttributes() fails.
LAOParameters allFieldsSet() {
  LAOParameters p;
  p.radius = 12.5;
  p.offset = 0.75;
  p.stepFactor = 0.3;
  p.opacityUnitDistance = 1.25;
  p.rayFamily = RayFamily::TetrahedronFaces;
  p.subdivision = 2;
  p.weightDirection = {0.1, -0.2, 0.97};
  p.weightBias = 0.4;
  p.emission.enabled = true;
  p.emission.color.points = {{100, {1, 0.2, 0.1}}, {300.5, {0.9, 0.8, 0.1}}};
  p.emission.strength.points = {{100, 0}, {200, 1.5}};
  p.emission.gain = 3.0;
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-500, 0}, {0, 0.05}, {400, 0.5}};
  p.clipPlanes = {{{1, 2, 3}, {0, 0, 1}}, {{-4.5, 0, 0.1}, {0.6, 0.8, 0}}};
  p.clipMode = ClipMode::Context;
  return p;
}

} // namespace

TEST(TransferFunction, EvaluatesPiecewiseLinearWithClamping) {
  const ScalarFunction f = parseScalarFunction("6 0 0 100 1 200 0.5", "test");
  EXPECT_DOUBLE_EQ(f.evaluate(-50), 0.0);
  EXPECT_DOUBLE_EQ(f.evaluate(50), 0.5);
  EXPECT_DOUBLE_EQ(f.evaluate(150), 0.75);
  EXPECT_DOUBLE_EQ(f.evaluate(1000), 0.5);
  const ColorFunction c = parseColorFunction("8 0 0 0 0 10 1 0.5 0", "test");
  EXPECT_DOUBLE_EQ(c.evaluate(5).g, 0.25);
}

TEST(TransferFunction, SlicerStringRoundTrips) {
  const std::string opacity = "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882";
  const std::string color =
      "16 -3024 0 0 0 -16.4458 0.729412 0.254902 0.301961 641.385 0.905882 0.815686 0.552941 3071 1 1 1";
  EXPECT_EQ(formatScalarFunction(parseScalarFunction(opacity, "o")), opacity);
  EXPECT_EQ(formatColorFunction(parseColorFunction(color, "c")), color);
  const ScalarFunction f{{{1e-7, 1.0 / 3.0}, {0.1, 2.0 / 3.0}}};
  EXPECT_EQ(parseScalarFunction(formatScalarFunction(f), "f").points, f.points); // exact doubles
}

TEST(TransferFunction, MalformedStringsAreRejected) {
  EXPECT_NE(test::errorOf([] { parseScalarFunction("", "opacity"); }).find("empty"), std::string::npos);
  EXPECT_NE(test::errorOf([] { parseScalarFunction("4 0 0 1", "opacity"); }).find("count says 4"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseScalarFunction("3 0 0 1", "opacity"); }).find("multiple of 2"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseScalarFunction("4 0 0 x 1", "opacity"); }).find("'x'"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseScalarFunction("4 10 0 5 1", "opacity"); }).find("non-decreasing"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseColorFunction("4 0 1 2 0", "color"); }).find("color component 2"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { parseColorFunction("8 0 0 0 0 1 1 1", "color"); }).find("count says 8"),
            std::string::npos);
}

TEST(LAOParameters, AttributesRoundTripEveryField) {
  const LAOParameters p = allFieldsSet();
  const AttributeMap m = p.toAttributes();
  EXPECT_EQ(m.at("version"), "1");
  EXPECT_EQ(m.at("rayFamily"), "tetrahedron-faces");
  EXPECT_EQ(m.at("clipMode"), "context");
  const LAOParameters q = LAOParameters::fromAttributes(m);
  EXPECT_TRUE(q == p);
  // Each attribute matters: dropping any one of them changes the result or is refused as inconsistent.
  for (const auto& kv : m) {
    if (kv.first == "version") continue;
    AttributeMap less = m;
    less.erase(kv.first);
    bool same = false;
    try {
      same = LAOParameters::fromAttributes(less) == p;
    } catch (const Error&) {
    }
    EXPECT_FALSE(same) << "attribute " << kv.first << " is not read";
  }
}

TEST(LAOParameters, DefaultsAreValidAndMissingKeysKeepThem) {
  EXPECT_NO_THROW(LAOParameters().validate());
  EXPECT_TRUE(LAOParameters::fromAttributes({}) == LAOParameters());
}

// As 3D Slicer's nodes read a file: each attribute the file lacks keeps the value the object had.
TEST(LAOParameters, MissingKeysKeepTheBaseValues) {
  const LAOParameters base = allFieldsSet();
  EXPECT_TRUE(LAOParameters::fromAttributes({}, base) == base);
  const LAOParameters q = LAOParameters::fromAttributes({{"radius", "7"}}, base);
  EXPECT_EQ(q.radius, 7.0);
  LAOParameters expected = base;
  expected.radius = 7.0;
  EXPECT_TRUE(q == expected);
}

TEST(LAOParameters, MalformedAttributesNameFieldAndValue) {
  const AttributeMap good = allFieldsSet().toAttributes();
  struct Bad {
    const char* key;
    const char* value;
    const char* expect;
  };
  const Bad cases[] = {
      {"radius", "abc", "'abc'"},           {"radius", "-2", "radius"},
      {"offset", "20", "offset"},           {"rayFamily", "cube", "cube"},
      {"subdivision", "1.5", "'1.5'"},      {"subdivision", "9", "subdivision"},
      {"weightBias", "1.5", "weightBias"},  {"weightDirection", "1 2", "expected 3"},
      {"clipMode", "slab", "slab"},         {"clipPlanes", "5 1 2 3 4 5", "count"},
      {"emissionEnabled", "yes", "'yes'"},  {"absorptionOpacity", "2 0 1.5", "[0, 1]"},
      {"version", "99", "versions 1 to 1"}, {"emissionColor", "4 0 2 0 0", "color component"}};
  for (const Bad& b : cases) {
    AttributeMap m = good;
    m[b.key] = b.value;
    const std::string err = test::errorOf([&] { LAOParameters::fromAttributes(m); });
    EXPECT_NE(err.find(b.expect), std::string::npos) << b.key << "=" << b.value << " gave: '" << err << "'";
  }
}

TEST(VolumeProperty, SlicerAttributesRoundTrip) {
  AttributeMap slicer = {{"name", "CT-Bone"},
                         {"scalarOpacity", "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882"},
                         {"colorTransfer", "8 -3024 0 0 0 3071 1 1 1"},
                         {"gradientOpacity", "4 0 1 255 1"}, // Slicer attribute LAO does not use
                         {"specularPower", "10"},
                         {"specular", "0.2"},
                         {"shade", "1"},
                         {"ambient", "0.1"},
                         {"diffuse", "0.9"}};
  const VolumeProperty vp = VolumeProperty::fromAttributes(slicer);
  EXPECT_EQ(vp.name, "CT-Bone");
  EXPECT_DOUBLE_EQ(vp.scalarOpacity.evaluate(641.385), 0.715686);
  EXPECT_TRUE(VolumeProperty::fromAttributes(vp.toAttributes()) == vp);
  slicer.erase("scalarOpacity");
  EXPECT_NE(test::errorOf([&] { VolumeProperty::fromAttributes(slicer); }).find("scalarOpacity"),
            std::string::npos);
}

// ---- The field table -------------------------------------------------------------------------------------

namespace {
// Each member of LAOParameters changed by hand, independently of the table: a member the table misses is
// then invisible to operator== and the test naming it fails.
const std::map<std::string, std::function<void(Settings&)>>& memberChanges() {
  static const std::map<std::string, std::function<void(Settings&)>> changes = {
      {"radius", [](Settings& s) { s.lao.radius = 7.0; }},
      {"offset", [](Settings& s) { s.lao.offset = 0.25; }},
      {"stepFactor", [](Settings& s) { s.lao.stepFactor = 0.75; }},
      {"opacityUnitDistance", [](Settings& s) { s.lao.opacityUnitDistance = 1.5; }},
      {"rayFamily", [](Settings& s) { s.lao.rayFamily = RayFamily::IcosahedronVertices; }},
      {"subdivision", [](Settings& s) { s.lao.subdivision = 3; }},
      {"weightDirection",
       [](Settings& s) {
         s.lao.weightDirection = {1, 0, 0};
       }},
      {"weightBias", [](Settings& s) { s.lao.weightBias = 0.5; }},
      {"emissionEnabled", [](Settings& s) { s.lao.emission.enabled = !s.lao.emission.enabled; }},
      {"emissionColor",
       [](Settings& s) {
         s.lao.emission.color.points.push_back({900, {0.5, 0.5, 0.5}});
       }},
      {"emissionStrength",
       [](Settings& s) {
         s.lao.emission.strength.points.push_back({900, 0.5});
       }},
      {"emissionGain", [](Settings& s) { s.lao.emission.gain = 2.5; }},
      {"absorptionEnabled", [](Settings& s) { s.lao.absorption.enabled = !s.lao.absorption.enabled; }},
      {"absorptionOpacity",
       [](Settings& s) {
         s.lao.absorption.opacity.points.push_back({900, 0.5});
       }},
      {"clipPlanes",
       [](Settings& s) {
         s.lao.clipPlanes.push_back({{0, 0, 0}, {1, 0, 0}});
       }},
      {"clipMode", [](Settings& s) { s.lao.clipMode = ClipMode::Context; }},
      // the rows beyond the LAO parameters (Settings.h)
      {"multiresolution", [](Settings& s) { s.lodMode = LODMode::Full; }},
      {"multiresolutionBudgetMB", [](Settings& s) { s.lodBudgetMB = 64; }},
      {"lightLOD", [](Settings& s) { s.lightLOD = 0.7; }},
      {"engine", [](Settings& s) { s.engine = Engine::CPU; }},
      {"sliceSubdivision", [](Settings& s) { s.sliceSubdivision = 2; }},
      {"shading", [](Settings& s) { s.shading = Shading::Phong; }},
      {"renderStepFactor", [](Settings& s) { s.renderStep = 0.25; }},
      {"exposure", [](Settings& s) { s.exposure = 1.5; }},
      {"renderEmission", [](Settings& s) { s.renderEmission = false; }},
      {"lightRead", [](Settings& s) { s.lightRead = LightRead::Linear; }},
      {"jitter", [](Settings& s) { s.jitter = false; }},
      {"projection", [](Settings& s) { s.projection = Projection::Perspective; }},
  };
  return changes;
}

// Valid settings whose TFs have points and whose LOD is auto, so every field, the enabled flags and light
// LOD too, can change alone.
Settings base() {
  Settings s;
  LAOParameters& p = s.lao;
  p.emission.color.points = {{100, {1, 0.5, 0}}};
  p.emission.strength.points = {{100, 0}, {400, 1}};
  p.absorption.opacity.points = {{-200, 0}, {300, 0.2}};
  s.lodMode = LODMode::Auto;
  return s;
}

// A value inside f's range other than the current one, chosen from the table alone (kind and range).
void setInRange(const ParameterField& f, Settings& p) {
  const Range r = fieldRange(f, p);
  const double lo = std::isinf(r.lo) ? -10.0 : r.lo, hi = std::isinf(r.hi) ? lo + 10.0 : r.hi;
  auto inside = [&](double t) { return lo + t * (hi - lo); };
  std::visit(
      Overloaded{
          [&](FieldRef<double> ref) { ref(p) = inside(ref(p) == inside(0.375) ? 0.625 : 0.375); },
          [&](FieldRef<int> ref) { ref(p) = ref(p) + 1 <= r.hi ? ref(p) + 1 : ref(p) - 1; },
          [&](FieldRef<bool> ref) { ref(p) = !ref(p); },
          [&](const EnumRef& e) { e.set(p, (e.get(p) + 1) % e.count); },
          [&](FieldRef<glm::dvec3> ref) {
            ref(p) = {0.36, -0.48, 0.8};
          },
          [&](FieldRef<ScalarFunction> ref) {
            ref(p).points = {{-50, inside(0.25)}, {250.5, inside(0.75)}};
          },
          [&](FieldRef<ColorFunction> ref) {
            ref(p).points = {{-50, glm::dvec3(inside(0.25))}, {250.5, {inside(0.5), inside(0.75), lo}}};
          },
          [&](FieldRef<std::vector<ClipPlane>> ref) {
            ref(p).push_back({{1, -2, 3.5}, {0, 0.6, 0.8}});
          },
      },
      f.slot);
}

// Light LOD needs auto multiresolution (its rule): every row but that one can change at once.
bool tiedToLightLOD(const ParameterField& f) {
  return std::string(f.key) == "multiresolution";
}

bool onlyFieldDiffers(const Settings& a, const Settings& b, const std::string& key) {
  for (const ParameterField& f : parameterFields())
    if (fieldEquals(f, a, b) != (key != f.key)) return false;
  return true;
}
} // namespace

TEST(ParameterTable, ListsEveryFieldOnceWithItsSavedName) {
  // The saved names of version 1, in order: renaming or removing one breaks MRML scenes and preset files. A
  // row added to the table is a new name and needs no edit here (it may come anywhere after the LAO rows).
  const std::vector<std::string> expected = {"radius",
                                             "offset",
                                             "stepFactor",
                                             "opacityUnitDistance",
                                             "rayFamily",
                                             "subdivision",
                                             "weightDirection",
                                             "weightBias",
                                             "emissionEnabled",
                                             "emissionColor",
                                             "emissionStrength",
                                             "emissionGain",
                                             "absorptionEnabled",
                                             "absorptionOpacity",
                                             "clipPlanes",
                                             "clipMode",
                                             "multiresolution",
                                             "multiresolutionBudgetMB",
                                             "lightLOD",
                                             "engine",
                                             "sliceSubdivision",
                                             "shading",
                                             "renderStepFactor",
                                             "exposure",
                                             "renderEmission",
                                             "lightRead",
                                             "jitter",
                                             "projection"};
  const std::size_t laoRows = 16;
  std::vector<std::string> keys;
  std::set<std::string> json;
  for (const ParameterField& f : parameterFields()) {
    EXPECT_EQ(f.isLAO(), keys.size() < laoRows) << f.key;
    keys.push_back(f.key);
    EXPECT_TRUE(json.insert(f.json).second) << f.json << " is used twice";
    EXPECT_GT(std::string(f.help).size(), 10u) << f.key << " has no help";
    EXPECT_EQ(&parameterField(f.key), &f);
  }
  std::vector<std::string> kept; // the saved names still there, in the table's order
  std::copy_if(keys.begin(), keys.end(), std::back_inserter(kept), [&](const std::string& k) {
    return std::find(expected.begin(), expected.end(), k) != expected.end();
  });
  EXPECT_EQ(kept, expected);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size()) << "a name used twice";
  // The hand-written member edits (the independent reference of the equality test) cover the saved names.
  for (const std::string& k : expected) EXPECT_EQ(memberChanges().count(k), 1u) << k;
  EXPECT_EQ(LAOParameters().toAttributes().size(), laoRows + 1); // + "version"
  EXPECT_EQ(Settings().toAttributes().size(), keys.size() + 1);
  EXPECT_EQ(std::string(parameterField("emissionGain").json), "emission.gain");
  EXPECT_EQ(std::string(parameterField("radius").cli), "--radius");
  EXPECT_EQ(rangeText(parameterField("offset")), "[0, 0.999 x radius] mm");
  EXPECT_EQ(enumChoices(parameterField("clipMode")), "cropped or context");
  EXPECT_THROW(parameterField("radious"), Error);
}

TEST(ParameterTable, EqualityDetectsAChangeInEachField) {
  for (const auto& [key, change] : memberChanges()) {
    Settings p = base();
    change(p);
    EXPECT_FALSE(p == base()) << "operator== misses " << key << ": is it in the field table?";
    EXPECT_EQ(p.lao == base().lao, !parameterField(key).isLAO()) << key;
    EXPECT_TRUE(onlyFieldDiffers(p, base(), key)) << key << " is not the table entry that compares it";
  }
}

TEST(ParameterTable, EachFieldRoundTripsThroughAttributes) {
  Settings all = base();
  for (const ParameterField& f : parameterFields()) {
    Settings p = base();
    setInRange(f, p);
    if (!tiedToLightLOD(f)) setInRange(f, all);
    EXPECT_TRUE(onlyFieldDiffers(p, base(), f.key)) << f.key;
    EXPECT_NO_THROW(p.validate()) << f.key << " = " << formatField(f, p);
    const Settings q = Settings::fromAttributes(p.toAttributes(), Settings());
    EXPECT_TRUE(q == p) << f.key << " = " << formatField(f, p) << " reads back as " << formatField(f, q);
    EXPECT_TRUE(LAOParameters::fromAttributes(p.lao.toAttributes()) == p.lao) << f.key;
  }
  EXPECT_NO_THROW(all.validate());
  EXPECT_TRUE(Settings::fromAttributes(all.toAttributes(), Settings()) == all);
  for (const ParameterField& f : parameterFields())
    EXPECT_NE(fieldEquals(f, all, base()), !tiedToLightLOD(f)) << f.key << " kept its value";
}

TEST(ParameterTable, EachFieldRoundTripsThroughJson) {
#ifdef LAO_TEST_JSON
  Settings all = base();
  for (const ParameterField& f : parameterFields()) {
    Settings s = base();
    setInRange(f, s);
    if (!tiedToLightLOD(f)) setInRange(f, all);
    Preset p;
    p.lao = s.lao;
    p.settings = s;
    p.hasSettings = true;
    const Preset q = presetFromJsonText(presetToJsonText(p), "roundtrip.json");
    Settings back = q.settings;
    back.lao = q.lao;
    EXPECT_TRUE(back == s) << f.key << " = " << formatField(f, s) << " reads back as "
                           << formatField(f, back);
  }
  Preset p;
  p.lao = all.lao;
  p.settings = all;
  p.hasSettings = true;
  const Preset q = presetFromJsonText(presetToJsonText(p), "roundtrip.json");
  EXPECT_TRUE(q.lao == all.lao && q.settings.lodBudgetMB == all.lodBudgetMB);
#else
  GTEST_SKIP()
      << "Presets.h (LAOIO) is not on this suite's include path: link LAOIO to run the JSON round trip";
#endif
}

TEST(ParameterTable, ValidateRefusesEachFieldJustOutsideItsRange) {
  for (const ParameterField& f : parameterFields()) {
    std::vector<std::function<void(Settings&)>> breaks;
    const Range r = fieldRange(f, base());
    auto below = [&](double v) { return r.loOpen ? v : std::nextafter(v, -INFINITY); };
    auto above = [&](double v) { return r.hiOpen ? v : std::nextafter(v, INFINITY); };
    switch (f.kind()) {
    case FieldKind::Double:
      if (!std::isinf(r.lo)) breaks.push_back([&](Settings& p) { fieldValue<double>(f, p) = below(r.lo); });
      if (!std::isinf(r.hi)) breaks.push_back([&](Settings& p) { fieldValue<double>(f, p) = above(r.hi); });
      breaks.push_back([&](Settings& p) { fieldValue<double>(f, p) = NAN; });
      break;
    case FieldKind::Int: // below the range: past the special value there (sliceSubdivision's 0 = auto)
      breaks.push_back([&](Settings& p) {
        fieldValue<int>(f, p) = static_cast<int>(r.lo) - (f.isSpecial(r.lo - 1) ? 2 : 1);
      });
      breaks.push_back([&](Settings& p) { fieldValue<int>(f, p) = static_cast<int>(r.hi) + 1; });
      break;
    case FieldKind::Enum:
      breaks.push_back(
          [&](Settings& p) { std::get<EnumRef>(f.slot).set(p, std::get<EnumRef>(f.slot).count); });
      break;
    case FieldKind::Bool: // on, with the TFs it needs emptied: its rule (the others take any value)
      if (f.rule)
        breaks.push_back([&](Settings& p) {
          p = Settings();
          fieldValue<bool>(f, p) = true;
        });
      break;
    case FieldKind::Vec3: // the rule (a direction when weightBias > 0), then the range of its length
      breaks.push_back([&](Settings& p) {
        fieldValue<glm::dvec3>(f, p) = glm::dvec3(0.0);
        p.lao.weightBias = 0.5;
      });
      breaks.push_back([&](Settings& p) { fieldValue<glm::dvec3>(f, p) = glm::dvec3(NAN); });
      break;
    case FieldKind::ScalarTF:
      breaks.push_back([&](Settings& p) {
        fieldValue<ScalarFunction>(f, p).points.push_back({0, below(r.lo)});
      });
      breaks.push_back([&](Settings& p) {
        fieldValue<ScalarFunction>(f, p).points.push_back({900, above(r.hi)});
      });
      break;
    case FieldKind::ColorTF:
      breaks.push_back([&](Settings& p) {
        fieldValue<ColorFunction>(f, p).points.push_back({900, {0, below(r.lo), 0}});
      });
      breaks.push_back([&](Settings& p) {
        fieldValue<ColorFunction>(f, p).points.push_back({900, {0, 0, above(r.hi)}});
      });
      break;
    case FieldKind::ClipPlanes:
      breaks.push_back([&](Settings& p) {
        fieldValue<std::vector<ClipPlane>>(f, p) = {{{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, below(r.lo), 0}}};
      });
      break;
    }
    ASSERT_TRUE(!breaks.empty() || (f.kind() == FieldKind::Bool && !f.rule)) << f.key;
    for (std::size_t i = 0; i < breaks.size(); ++i) {
      Settings p = base();
      breaks[i](p);
      const std::string err = test::errorOf([&] { f.isLAO() ? p.lao.validate() : p.validate(); });
      EXPECT_NE(err.find(cat(ownerName(f), " ", f.key)), std::string::npos)
          << f.key << " case " << i << ": '" << err << "'";
      EXPECT_NE(err.find("expected"), std::string::npos) << f.key << " case " << i << ": '" << err << "'";
    }
  }
  // The message carries the value and the range, as for every scalar field.
  LAOParameters p;
  p.offset = 9.995;
  EXPECT_EQ(test::errorOf([&] { p.validate(); }), "LAOParameters offset (mm) = 9.995, expected [0, 9.99]");
  p = LAOParameters();
  p.clipPlanes = {{{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, 0}}};
  EXPECT_NE(test::errorOf([&] { p.validate(); }).find("clipPlanes[1] (mm) = normal (0 0 0)"),
            std::string::npos);
}

TEST(ParameterTable, RangesHaveOpenAndClosedEnds) {
  const Range closed{0.01, 4.0}, halfOpen{0.0, 100.0, true, false}, unbounded{1e-9};
  EXPECT_TRUE(closed.contains(0.01) && closed.contains(4.0) && !closed.contains(4.0000001));
  EXPECT_FALSE(halfOpen.contains(0.0));
  EXPECT_TRUE(halfOpen.contains(100.0));
  EXPECT_FALSE(closed.contains(NAN));
  EXPECT_EQ(closed.text(), "[0.01, 4]");
  EXPECT_EQ(halfOpen.text(), "(0, 100]");
  EXPECT_EQ(unbounded.text(), "[1e-09, inf)");
}
