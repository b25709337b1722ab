// Fuzz target: the volume reader on NRRD files (header and data): readVolumeFile through ITK's NrrdImageIO,
// with a 64 MB limit so a header may not ask for more.
#include "FuzzInput.h"

#include "LAOCore/Error.h"
#include "LAOIO/VolumeIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lao::fuzz::writeScratch("volume.nrrd", data, size);
  lao::ReadOptions o;
  o.maxBytes = std::size_t(64) << 20;
  try {
    lao::readVolumeFile(path, o);
  } catch (const lao::Error&) {
  }
  return 0;
}
