// Transfer-function strings (Slicer's vtkMRMLVolumePropertyNode format) and LAOParameters attributes.
#include "Error.h"
#include "LAOParameters.h"
#include "VolumeProperty.h"

#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <functional>

using namespace lao;

namespace {
// Every field set away from its default, so a field dropped by toAttributes() or fromAttributes() fails.
LAOParameters allFieldsSet() {
  LAOParameters p;
  p.radius = 12.5;
  p.offset = 0.75;
  p.stepFactor = 0.3;
  p.opacityUnitDistance = 1.25;
  p.rayFamily = RayFamily::IcosahedronFaces;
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
  EXPECT_EQ(m.at("rayFamily"), "icosahedron-faces");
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
