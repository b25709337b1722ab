// 3D Slicer's own presets.xml (../shared/data/slicer): every VolumeProperty entry loads as Slicer defines it.
#include "LAOCore/TransferFunction.h"
#include "LAOIO/Presets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;
using namespace lao;

namespace {
std::string presetsXml() {
  return (fs::path(LAO_SHARED_DATA) / "slicer" / "presets.xml").string();
}
} // namespace

#define REQUIRE_PRESETS()                                                                                    \
  if (!fs::is_regular_file(presetsXml()))                                                                    \
  GTEST_SKIP() << "3D Slicer presets.xml not found at '" << presetsXml()                                     \
               << "' (set the CMake cache variable LAO_SHARED_DATA)"

TEST(SlicerPresetsData, AllThirtyOneEntriesLoad) {
  REQUIRE_PRESETS();
  std::vector<std::string> skipped;
  const auto presets = readSlicerPresetsXml(presetsXml(), &skipped);
  EXPECT_EQ(presets.size(), 31u);
  EXPECT_TRUE(skipped.empty()) << skipped.front();
}

// Independent check: the attribute strings read with a regular expression, parsed again and compared.
TEST(SlicerPresetsData, CTAAAMatchesTheFile) {
  REQUIRE_PRESETS();
  std::ifstream in(presetsXml());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, std::regex("<VolumeProperty[^>]*name=\"CT-AAA\"[^>]*>")));
  const std::string entry = m.str();
  auto attr = [&](const char* k) {
    std::smatch a;
    EXPECT_TRUE(std::regex_search(entry, a, std::regex(std::string(" ") + k + "=\"([^\"]*)\"")));
    return a[1].str();
  };
  PresetSearch s;
  s.slicerPresetsXml = presetsXml();
  const Preset p = findPreset("CT-AAA", s);
  EXPECT_EQ(formatScalarFunction(p.volumeProperty.scalarOpacity), attr("scalarOpacity"));
  EXPECT_EQ(formatColorFunction(p.volumeProperty.color), attr("colorTransfer"));
  EXPECT_DOUBLE_EQ(p.volumeProperty.specularPower, std::stod(attr("specularPower")));
  EXPECT_DOUBLE_EQ(p.volumeProperty.ambient, std::stod(attr("ambient")));
  EXPECT_NEAR(p.volumeProperty.scalarOpacity.evaluate(166.222), 0.686275, 1e-12);
}
