// Presets and parameter files: LAO JSON (every field round-trips), Slicer .vp and presets.xml parsing.
#include "LAOCore/Error.h"
#include "LAOIO/Presets.h"

#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace fs = std::filesystem;
using namespace lao;

namespace {
using test::TempDir;

Preset everyFieldSet() {
  Preset p;
  p.name = "Test preset";
  p.description = "all fields away from their defaults";
  VolumeProperty& v = p.volumeProperty;
  v.name = p.name;
  v.color.points = {{-1000, {0, 0, 0}}, {200.25, {0.9, 0.5, 0.1}}};
  v.scalarOpacity.points = {{-1000, 0}, {150, 0.125}, {900, 0.75}};
  v.shade = false;
  v.ambient = 0.3;
  v.diffuse = 0.6;
  v.specular = 0.4;
  v.specularPower = 30;
  LAOParameters& l = p.lao;
  l.radius = 7.5;
  l.offset = 0.25;
  l.stepFactor = 0.4;
  l.opacityUnitDistance = 2.0;
  l.rayFamily = RayFamily::TetrahedronFaces;
  l.subdivision = 2;
  l.weightDirection = {0, 0.6, 0.8};
  l.weightBias = 0.5;
  l.emission.enabled = true;
  l.emission.color.points = {{100, {1, 0, 0}}};
  l.emission.strength.points = {{100, 0.5}, {300, 2}};
  l.emission.gain = 1.5;
  l.absorption.enabled = true;
  l.absorption.opacity.points = {{0, 0.1}, {500, 0.9}};
  l.clipPlanes = {{{1, 2, 3}, {0, 0, -1}}};
  l.clipMode = ClipMode::Context;
  return p;
}

} // namespace

TEST(PresetJson, RoundTripsEveryField) {
  TempDir dir;
  const Preset p = everyFieldSet();
  const std::string path = (dir.path / "p.json").string();
  writePresetJson(p, path);
  const Preset q = readPresetJson(path);
  EXPECT_EQ(q.name, p.name);
  EXPECT_EQ(q.description, p.description);
  EXPECT_TRUE(q.volumeProperty == p.volumeProperty);
  EXPECT_TRUE(q.lao == p.lao);
  EXPECT_TRUE(q.hasVolumeProperty && q.hasLao);
  EXPECT_EQ(fs::directory_iterator(dir.path)->path().filename(), "p.json"); // no temp file left
}

TEST(PresetJson, PartialFileKeepsDefaults) {
  const Preset p = presetFromJsonText(R"({"lao": {"radius": 4}})", "params.json");
  EXPECT_FALSE(p.hasVolumeProperty);
  EXPECT_TRUE(p.hasLao);
  EXPECT_EQ(p.lao.radius, 4.0);
  EXPECT_EQ(p.lao.offset, LAOParameters().offset);
}

TEST(PresetJson, ErrorsNameFileFieldAndValue) {
  struct Bad {
    const char* json;
    const char* expect;
  };
  const Bad cases[] = {
      {"{", "not valid JSON"},
      {R"({"lao": {"radius": "ten"}})", "lao.radius: '\"ten\"' is not a number"},
      {R"({"lao": {"radius": -3}})", "radius (mm) = -3"},
      {R"({"lao": {"radios": 3}})", "unknown key 'radios'"},
      {R"({"lao": {"rayFamily": "cube"}})", "cube"},
      {R"({"lao": {"emission": {"color": [[0, 1, 1]]}}})", "lao.emission.color[0]"},
      {R"({"lao": {"clipPlanes": [{"origin": [0, 0, 0]}]}})", "lao.clipPlanes[0]: needs both"},
      {R"({"volumeProperty": {"scalarOpacity": [[0, 1.5]]}})", "value 1.5"},
      {R"({"format": "vtk", "lao": {}})", "format"},
      {R"({"version": 7})", "version: 7"},
  };
  for (const Bad& b : cases) {
    const std::string err = test::errorOf([&] { presetFromJsonText(b.json, "my.json"); });
    EXPECT_NE(err.find("my.json"), std::string::npos) << b.json << " -> " << err;
    EXPECT_NE(err.find(b.expect), std::string::npos) << b.json << " -> " << err;
  }
}

TEST(PresetJson, BuiltinPresetsLoadAndDiffer) {
  for (const char* name : {"ct-bone", "ct-soft-tissue", "ct-vessels", "ct-lung"}) {
    const Preset p = findPreset(name);
    EXPECT_FALSE(p.name.empty()) << name;
    EXPECT_TRUE(p.hasVolumeProperty && p.hasLao) << name;
    EXPECT_TRUE(p.lao.absorption.enabled) << name << ": every built-in preset keeps faint tissue occluding";
  }
  EXPECT_TRUE(findPreset("ct-vessels").lao.emission.enabled);
  EXPECT_FALSE(findPreset("ct-bone").volumeProperty == findPreset("ct-lung").volumeProperty);
}

TEST(SlicerPresets, VpFileReadsSlicersLineOrder) {
  TempDir dir;
  // Slicer's .vp: interpolation, shade, diffuse, ambient, specular, power, opacity, gradient opacity, color.
  const std::string path = dir.write("Bone.vp", "1\n1\n0.9\n0.1\n0.2\n10\n4 -3024 0 3071 0.7\n4 0 1 255 1\n"
                                                "8 -3024 0 0 0 3071 1 1 1\n");
  const Preset p = findPreset(path);
  EXPECT_EQ(p.name, "Bone");
  EXPECT_DOUBLE_EQ(p.volumeProperty.diffuse, 0.9);
  EXPECT_DOUBLE_EQ(p.volumeProperty.ambient, 0.1);
  EXPECT_DOUBLE_EQ(p.volumeProperty.scalarOpacity.evaluate(3071), 0.7);
  EXPECT_FALSE(p.hasLao);
  const std::string shortFile = dir.write("Short.vp", "1\n1\n0.9\n");
  EXPECT_NE(test::errorOf([&] { readSlicerVp(shortFile); }).find("3 non-empty lines, expected 9"),
            std::string::npos);
}

TEST(SlicerPresets, XmlSkipsBrokenEntriesAndReportsThem) {
  TempDir dir;
  const std::string path = dir.write("presets.xml", R"(<?xml version="1.0"?>
<MRML>
  <VolumeProperty name="Good" scalarOpacity="4 0 0 100 1" colorTransfer="8 0 0 0 0 100 1 1 1" ambient="0.2"/>
  <VolumeProperty name="Broken" scalarOpacity="4 0 0 100" colorTransfer="8 0 0 0 0 100 1 1 1"/>
</MRML>)");
  std::vector<std::string> skipped;
  const auto presets = readSlicerPresetsXml(path, &skipped);
  ASSERT_EQ(presets.size(), 1u);
  EXPECT_EQ(presets[0].name, "Good");
  EXPECT_DOUBLE_EQ(presets[0].volumeProperty.ambient, 0.2);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find("Broken"), std::string::npos);
  PresetSearch s;
  s.slicerPresetsXml = path;
  EXPECT_EQ(findPreset("good", s).name, "Good"); // case-insensitive fallback
  EXPECT_NE(test::errorOf([&] { findPreset("Broken", s); }).find("cannot be used"), std::string::npos);
  const std::string missing = test::errorOf([&] { findPreset("CT-Nothing", s); });
  EXPECT_NE(missing.find("available:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("ct-bone"), std::string::npos) << missing;
  const std::string notXml = dir.write("bad.xml", "<MRML><VolumeProperty name=");
  EXPECT_NE(test::errorOf([&] { readSlicerPresetsXml(notXml); }).find("not valid XML"), std::string::npos);
}
