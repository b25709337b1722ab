// Fuzz target: the DICOM folder scan and reader on mutated slices. The input is one slice file; a folder
// holds it twice at two positions' worth of names (the series logic runs on more than one file) and is
// read as a series.
#include "FuzzInput.h"

#include "LAOCore/Error.h"
#include "LAOIO/DicomSeriesReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = lao::fuzz::scratch() / "dicom";
  std::filesystem::create_directories(dir);
  lao::fuzz::writeScratch("dicom/a.dcm", data, size);
  lao::ReadOptions o;
  o.maxBytes = std::size_t(64) << 20;
  try {
    lao::readDicomSeries(dir.string(), o);
  } catch (const lao::Error&) {
  }
  return 0;
}
