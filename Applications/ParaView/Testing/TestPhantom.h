#pragma once
// The test input of the ParaView tests, written by the test itself (no `lao` needed).
#include "LAOCore/Phantom.h"

#include <cstdio>
#include <fstream>
#include <string>

namespace lao::paraview::test {

// The head phantom as a raw NRRD (what `lao phantom` writes: LPS, voxel 0 at the origin), little-endian.
inline void writePhantom(int n, const std::string& path) {
  const lao::Volume v = lao::makeHeadPhantom(n);
  const lao::Geometry& g = v.geometry;
  std::ofstream f(path + ".part", std::ios::binary);
  f.precision(17);
  f << "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: " << g.dims.x << " "
    << g.dims.y << " " << g.dims.z << "\nspace directions: (" << g.spacing.x << ",0,0) (0," << g.spacing.y
    << ",0) (0,0," << g.spacing.z << ")\nkinds: domain domain domain\nendian: little\nencoding: raw\n"
    << "space origin: (" << g.origin.x << "," << g.origin.y << "," << g.origin.z << ")\n\n";
  f.write(reinterpret_cast<const char*>(v.voxels.data()), static_cast<std::streamsize>(v.voxels.size() * 2));
  f.close();
  std::rename((path + ".part").c_str(), path.c_str());
}

} // namespace lao::paraview::test
