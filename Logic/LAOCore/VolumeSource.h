#pragma once
// A CT volume read slab by slab instead of held whole (volumes beyond memory): the block pyramid is built
// from it in one pass over the slices, and the packed volume reads the full-resolution blocks it keeps
// from it again, a slab at a time. Implementations: the files that can be read so (LAOIO's
// openVolumeSource: raw NRRD, MetaImage) and a Volume in memory (tests, the same code path).
#include "LAOCore/Volume.h"

#include <cstdint>
#include <memory>
#include <string>

namespace lao {

class VolumeSource {
public:
  virtual ~VolumeSource() = default;
  virtual const Geometry& geometry() const = 0;
  // Slices [z0, z1) into out (x fastest, HU as int16). Safe to call from one thread at a time.
  virtual void readSlices(int z0, int z1, std::int16_t* out) const = 0;
  virtual std::string describe() const = 0; // the file, for messages
};

// A Volume in memory as a source (it must outlive the source).
class VolumeInMemory final : public VolumeSource {
public:
  explicit VolumeInMemory(const Volume& ct) : ct_(ct) {}
  const Geometry& geometry() const override { return ct_.geometry; }
  void readSlices(int z0, int z1, std::int16_t* out) const override;
  std::string describe() const override { return "a volume in memory"; }

private:
  const Volume& ct_;
};

} // namespace lao
