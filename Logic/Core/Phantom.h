#pragma once
// A synthetic head-like CT (HU) for demos and tests on machines without real data: soft-tissue
// ellipsoid, a skull shell with two orbits and a foramen, air outside, a ventricle-like cavity inside.
#include "Volume.h"

namespace lao {

// n voxels per side (>= 16), isotropic spacing so the head is about 200 mm wide.
Volume makeHeadPhantom(int n);

} // namespace lao
