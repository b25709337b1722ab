#pragma once
// A synthetic head-like CT (HU) for demos and tests on machines without real data: soft-tissue
// ellipsoid, a skull shell with two orbits and a foramen, air outside, a ventricle-like cavity inside.
#include "LAOCore/Volume.h"

namespace lao {

// The phantom's HU at a point (LPS mm, head centred on 0): the unsampled tissue model.
double headPhantomHU(const glm::dvec3& p);
constexpr int kPhantomMinSide = 16, kPhantomMaxSide = 4096;
// dims voxels (each in [kPhantomMinSide, kPhantomMaxSide]), isotropic spacing 220 mm / the largest side,
// centred on the head (about 200 mm wide): a shorter side scans a slab of the head. Built on all cores.
Volume makeHeadPhantom(const glm::ivec3& dims);
// The phantom's grid for dims (checked as above).
Geometry headPhantomGeometry(const glm::ivec3& dims);
// Slices [z0, z1) of the phantom on grid g (headPhantomGeometry), x fastest, into out: the same voxels as
// makeHeadPhantom, a slab at a time (lao phantom writes volumes larger than memory so).
void headPhantomSlices(const Geometry& g, int z0, int z1, std::int16_t* out);
inline Volume makeHeadPhantom(int n) {
  return makeHeadPhantom(glm::ivec3(n));
}

} // namespace lao
