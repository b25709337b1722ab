#pragma once
// A vtkImageData's grid as the engine's: ParaView's world frame is the engine's physical frame (no RAS flip:
// ParaView's readers keep the file's coordinates, as `lao` does), voxel 0 is the image's extent start. The
// LAO Light filter and its tests share it.
#include "LAOCore/Volume.h"

#include <vtkImageData.h>
#include <vtkMatrix3x3.h>

namespace lao::paraview {

inline Geometry geometryOf(vtkImageData* image) {
  int e[6];
  image->GetExtent(e);
  Geometry g;
  g.dims = {e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1};
  const double* s = image->GetSpacing();
  g.spacing = {s[0], s[1], s[2]};
  double o[3];
  image->TransformIndexToPhysicalPoint(e[0], e[2], e[4], o);
  g.origin = {o[0], o[1], o[2]};
  vtkMatrix3x3* d = image->GetDirectionMatrix();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) g.direction[c][r] = d->GetElement(r, c);
  return g;
}

} // namespace lao::paraview
