#pragma once
// Thin adapters between LAO's Core types and VTK: volumes as vtkImageData, geometry as 3D Slicer's IJKToRAS
// matrix, transfer functions as vtkColorTransferFunction / vtkPiecewiseFunction.
//
// Coordinates: lao::Geometry is LPS (ITK/DICOM). VTK objects made here are RAS, 3D Slicer's convention:
// RAS = diag(-1,-1,1) * LPS. vtkImageData geometry uses SetDirectionMatrix (VTK >= 9.0).
#include "LAOCore/TransferFunction.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <memory>
#include <vector>

class vtkColorTransferFunction;
class vtkFloatArray;
class vtkPiecewiseFunction;
class vtkShortArray;
class vtkVolumeProperty;

namespace lao {
// VTK has a global namespace vtk (vtkMeta.h): after `using namespace lao`, write lao::vtk:: in full.
namespace vtk {

// LPS <-> RAS for a point or direction: RAS = diag(-1,-1,1) LPS, its own inverse. Every conversion between
// the engine's LPS and VTK's or 3D Slicer's RAS goes through it.
inline glm::dvec3 lpsRAS(const glm::dvec3& v) {
  return {-v.x, -v.y, v.z};
}
// The same for a matrix whose columns are directions (the axes of a Geometry).
inline glm::dmat3 lpsRAS(const glm::dmat3& m) {
  return {lpsRAS(m[0]), lpsRAS(m[1]), lpsRAS(m[2])};
}

// 4x4 homogeneous IJK -> RAS: columns = RAS axis * spacing, translation = RAS origin.
vtkSmartPointer<vtkMatrix4x4> ijkToRAS(const Geometry& g);
// The reverse. Throws lao::Error when the bottom row is not (0,0,0,1), an axis has zero length (spacing 0),
// axes are not orthogonal (shear) or dims are not positive.
Geometry geometryFromIJKToRAS(const glm::ivec3& dims, vtkMatrix4x4* ijkToRAS);

// int16 scalars (VTK_SHORT, one component), origin/spacing/direction in RAS.
vtkSmartPointer<vtkImageData> toImageData(const Volume& v);
// The reverse. Geometry comes from the image's origin/spacing/direction (taken as RAS), or from ijkToRAS
// when given (3D Slicer's volume nodes keep geometry there and give the image spacing 1, origin 0).
// Voxel 0 is the image's extent start. Scalar types short, unsigned short, char, signed/unsigned char, int,
// float, double with one component; values are rounded (halves away from zero) and clamped to int16, NaN is
// refused. Other types, several components or an empty image throw lao::Error.
Volume fromImageData(vtkImageData* image, vtkMatrix4x4* ijkToRAS = nullptr);
// The LAO incident light: 3-component float, the same RAS geometry as toImageData(Volume).
vtkSmartPointer<vtkImageData> toImageData(const LightVolume& light);

// VTK arrays that read a buffer in place, without a copy on the calling thread: the array keeps its owner
// alive as long as VTK holds it (a script may keep a 3D Slicer node's array), and when VTK frees the array
// the owner's last reference is dropped on a background thread (releaseInBackground, LargeBuffer.h).
vtkSmartPointer<vtkShortArray> sharedArray(std::shared_ptr<std::vector<short>> data, int components);
vtkSmartPointer<vtkFloatArray> sharedArray(std::shared_ptr<const LightVolume> light); // 3 components

// Transfer functions. Nodes with midpoint 0.5 and sharpness 0 (3D Slicer's presets) map 1:1 to points.
// An interval whose start node has another midpoint/sharpness is curved in VTK: it is sampled at 32 points
// (VTK evaluating itself), so the piecewise-linear result follows VTK's curve. The same holds for every
// interval of a colour function not in RGB space or on a log10 scale, and of a log-scale opacity function.
// Samples are 1/32 of the interval apart, so a high sharpness (near a step) is followed only that closely.
// Clamping off (0 beyond the end nodes in VTK) and range colours become a point one ulp beyond each end
// (an unclamped vtkPiecewiseFunction also gives 0 at its first node itself; lao keeps the node value there).
//
// lao allows equal x for consecutive points (a step: at the step x the later point wins), VTK replaces a
// point added at an existing x. toVTK therefore moves the earlier point of a duplicate one ulp down
// (std::nextafter), which leaves every double x evaluating as in lao; fromVTK joins nodes one ulp apart
// back to equal x, so lao -> VTK -> lao is exact. (Three or more equal x: the hidden middle points take the
// doubles just below the step in VTK.) VTK 9.1: vtkPiecewiseFunction::FillFromDataPointer, which 3D Slicer
// uses to read preset strings, keeps equal x (the earlier point wins at the step x), while
// vtkColorTransferFunction::FillFromDataPointer replaces, dropping the earlier point of the pair.
ColorFunction fromVTK(vtkColorTransferFunction* f);
ScalarFunction fromVTK(vtkPiecewiseFunction* f);
void toVTK(const ColorFunction& in, vtkColorTransferFunction* out); // ClampingOn, RGB colour space
// The main TF and shading coefficients of component 0 of a vtkVolumeProperty (3D Slicer's
// vtkMRMLVolumePropertyNode holds one), as the pipeline takes them.
VolumeProperty fromVTK(vtkVolumeProperty* p);
void toVTK(const ScalarFunction& in, vtkPiecewiseFunction* out); // ClampingOn

} // namespace vtk
} // namespace lao
