#pragma once
// How far a ray set's LAO is from the converged ambient light (docs/METHOD.md, "LAO error"): a fixed,
// seeded sample of visible voxels is traced with the parameters' ray set and with a dense reference set
// (642 directions, icosahedron level 3) on the full-resolution CT, same R, a, step and TFs.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <cstdint>
#include <vector>

namespace lao {

struct LAOErrorOptions {
  int samples = 2000;     // voxels traced (fewer when fewer are visible)
  std::uint64_t seed = 1; // the sample is a function of the volume, the TF and this seed
  RayFamily referenceFamily = RayFamily::IcosahedronVertices;
  int referenceLevel = 3; // 642 directions
  double exposure = 2.0;  // RenderSettings::exposure: the drawn luminance is exposure x c(HU) x A
};

struct LAOErrorSample {
  glm::ivec3 voxel{0};
  glm::vec3 light{0.0f}, reference{0.0f}; // A with the parameters' ray set and with the reference set
  float luminance = 0.0f, referenceLuminance = 0.0f; // drawn luminance, clamped to [0, 1] like a pixel
};

struct ErrorStatistics {
  double rms = 0.0, p95 = 0.0, max = 0.0, mean = 0.0; // of the absolute differences
};

struct LAOErrorReport {
  std::vector<LAOErrorSample> samples; // in voxel order
  std::size_t visibleVoxels = 0;       // the population the sample is drawn from
  int directions = 0, referenceDirections = 0;
  ErrorStatistics light;     // |dA|, A as luminance (the ambient fraction when nothing emits)
  ErrorStatistics luminance; // |dY| of the drawn colour
  double meanLight = 0.0;    // mean reference A of the sample (the scale |dA| is read against)
};

// Visible voxel: the main TF gives its own HU a non-zero opacity (tissue the renderer draws). Throws
// lao::Error for invalid parameters or when no voxel is visible.
LAOErrorReport measureLAOError(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p,
                               const LAOErrorOptions& o = {});

ErrorStatistics errorStatistics(std::vector<double> absDifferences);

} // namespace lao
