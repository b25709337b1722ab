#pragma once
// The CT and its LAO light in the layout VTK's GPU ray caster draws them (Logic/LAOVTK/LAOPresentation.h):
// int16 components per voxel on the light's grid, component 0 the HU, then the light. Made on the worker
// that computed the light (lao::PipelineWorker), so a UI thread only hands the buffer to VTK.
//
// RGB: HU, light R, G, B (4 components). 3D Slicer's volume rendering draws 4 components as dependent
// (RGBA): VTK then builds the colour table from component 0's range and the opacity table from
// component 3's, which LAOPresentation remaps, so the layout is the same in every view.
// Grey: HU and the mean of the light's RGB (2 independent components): half the memory, no tint.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Volume.h"

#include <array>
#include <memory>
#include <vector>

namespace lao {

enum class DisplayLight { RGB, Grey };

struct DisplayOptions {
  DisplayLight light = DisplayLight::RGB;
  // The display grid: every step-th voxel of the CT along each axis (displayGrid), so a view of a volume
  // above the memory limit uploads step^3 times less (viewStep in LAOIO/VolumeIO.h picks it); 1: the CT's.
  int step = 1;
  // Voxels removed by the clip planes (both clip modes) get the lowest HU and no light, as 3D Slicer's
  // own volume clipping masks voxels: for views whose mapper cannot clip (Slicer's displayable manager).
  bool maskClipped = false;
};

struct DisplayVolume {
  std::shared_ptr<std::vector<short>> data; // components interleaved, x fastest
  int components = 4;
  Geometry geometry;
  // Stored light s means light s * unit / 32767 (unit: the largest light value, at least 1).
  float unit = 1.0f;
  // Each component's stored [min, max]: VTK builds its tables over these data ranges. A light component
  // whose voxels are all equal gets voxel 0 one step lower, so no range is empty.
  std::array<short, 4> lo{}, hi{};
  bool empty() const { return !data; }
};

// The CT grid's voxels (step i, step j, step k): (dims - 1) / step + 1 a side, spacing times step, the same
// origin and axes.
Geometry displayGrid(const Geometry& ct, int step);

// The HU on that grid, low-pass filtered before it is decimated (a separable tent of half-width step:
// weights (step - |d|) / step^2 per axis, so a 2-voxel bone shell neither vanishes nor aliases into rings
// between the samples), rounded; made once and kept with the volume (Image::derived). step 1: the voxels.
std::shared_ptr<const std::vector<std::int16_t>> displayHU(const Volume& ct, int step);

// `light` null: `fill` everywhere (the unoccluded start). Throws lao::Error when the light is not on the
// display grid (displayGrid(ct.geometry, options.step)); the HU are displayHU's.
DisplayVolume packDisplayVolume(const Volume& ct, const LightVolume* light, float fill,
                                const DisplayOptions& options, const LAOParameters& clipping);

} // namespace lao
