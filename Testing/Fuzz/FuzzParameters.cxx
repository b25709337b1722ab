// Fuzz target: the parameter and preset JSON (--params, Resources/Presets), LAOParameters::fromAttributes
// (what vtkMRMLLAOParametersNode reads from a scene) and the TF strings of 3D Slicer's format. Each input
// either parses or throws lao::Error; anything else (a crash, another exception, a leak) is a finding.
#include "FuzzInput.h"

#include "LAOCore/Error.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/TransferFunction.h"
#include "LAOCore/VolumeProperty.h"
#include "LAOIO/Presets.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    lao::presetFromJsonText(text, "fuzz.json");
  } catch (const lao::Error&) {
  }
  // "key=value" lines as MRML attributes.
  lao::AttributeMap m;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    if (const std::size_t eq = line.find('='); eq != std::string::npos)
      m[line.substr(0, eq)] = line.substr(eq + 1);
    start = end + 1;
  }
  try {
    const lao::LAOParameters p = lao::LAOParameters::fromAttributes(m);
    if (!(lao::LAOParameters::fromAttributes(p.toAttributes()) == p)) __builtin_trap(); // must round-trip
  } catch (const lao::Error&) {
  }
  try {
    lao::VolumeProperty::fromAttributes(m);
  } catch (const lao::Error&) {
  }
  try {
    const lao::ScalarFunction f = lao::parseScalarFunction(text, "fuzz");
    if (!(lao::parseScalarFunction(lao::formatScalarFunction(f), "again") == f)) __builtin_trap();
  } catch (const lao::Error&) {
  }
  try {
    lao::parseColorFunction(text, "fuzz");
  } catch (const lao::Error&) {
  }
  return 0;
}
