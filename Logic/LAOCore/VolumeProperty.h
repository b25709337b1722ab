#pragma once
// The main transfer function and shading coefficients, mirroring vtkMRMLVolumePropertyNode / Slicer's
// presets.xml VolumeProperty entries (attribute names are Slicer's).
#include "LAOCore/AttributeMap.h"
#include "LAOCore/TransferFunction.h"

#include <string>

namespace lao {

struct VolumeProperty {
  std::string name;
  ColorFunction color;          // "colorTransfer"
  ScalarFunction scalarOpacity; // "scalarOpacity": opacity per opacityUnitDistance (see LAOParameters)
  bool shade = true;            // Slicer's flag: gradient (Blinn-Phong) shading in Slicer's own renderer
  double ambient = 0.1;         // k_a, scales LAO incident light in Eq. 2 (LAO replaces the ambient term)
  double diffuse = 0.9;         // k_d
  double specular = 0.2;        // k_s
  double specularPower = 10.0;  // p

  void validate() const; // throws lao::Error naming the field
  AttributeMap toAttributes() const;
  // Reads Slicer's attribute names; unknown ones (id, selected, gradientOpacity...) are ignored.
  static VolumeProperty fromAttributes(const AttributeMap& m);
  bool operator==(const VolumeProperty& o) const;
};

} // namespace lao
