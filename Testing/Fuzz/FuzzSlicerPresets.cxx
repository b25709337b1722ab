// Fuzz target: 3D Slicer's presets.xml and .vp files (readSlicerPresetsXml, readSlicerVp).
#include "FuzzInput.h"

#include "LAOCore/Error.h"
#include "LAOIO/Presets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml = lao::fuzz::writeScratch("presets.xml", data, size);
  try {
    std::vector<std::string> skipped;
    lao::readSlicerPresetsXml(xml, &skipped);
  } catch (const lao::Error&) {
  }
  const std::string vp = lao::fuzz::writeScratch("preset.vp", data, size);
  try {
    lao::readSlicerVp(vp);
  } catch (const lao::Error&) {
  }
  return 0;
}
