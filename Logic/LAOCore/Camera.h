#pragma once
// Camera model shared by the CPU and (later) GL renderers so images compare pixel by pixel.
// World space is LPS (mm). Pixel (x, y), y from the top, looks through the pixel centre.
#include "LAOCore/Volume.h"

#include <glm/glm.hpp>

#include <string>

namespace lao {

enum class Projection { Orthographic, Perspective };

// Standard views named as in 3D Slicer: "anterior" looks at the patient's front (patient's right on
// screen left), "superior" looks down from the head with anterior up.
enum class ViewPreset { Anterior, Posterior, Left, Right, Superior, Inferior };
ViewPreset parseViewPreset(const std::string& s);
const char* toString(ViewPreset v);

struct Camera {
  Projection projection = Projection::Orthographic;
  glm::dvec3 position{0.0, -500.0, 0.0};
  glm::dvec3 focalPoint{0.0};
  glm::dvec3 viewUp{0.0, 0.0, 1.0};
  double viewAngle = 30.0;      // vertical full angle, degrees (perspective)
  double parallelScale = 100.0; // half the view height, mm (orthographic)

  // Fits the whole volume's bounding sphere in the view, from the preset's side.
  static Camera fromView(ViewPreset view, const Geometry& g, Projection projection);
  // The same for the voxel box [lo, hi] only (e.g. the visible tissue, visibleIndexBox).
  static Camera fromView(ViewPreset view, const Geometry& g, Projection projection, const glm::ivec3& lo,
                         const glm::ivec3& hi);
  // Frames the voxel box [lo, hi] tightly for an image of the given aspect (width / height): the box's
  // projection touches the image's edges (plus `margin`, a fraction of the view), so tissue that fills the
  // box fills the view; `zoom` > 1 then magnifies about the box's centre.
  static Camera fitBox(ViewPreset view, const Geometry& g, Projection projection, const glm::ivec3& lo,
                       const glm::ivec3& hi, double aspect, double margin = 0.02, double zoom = 1.0);

  // World-space ray through the centre of pixel (x, y) of a width x height image.
  void ray(int x, int y, int width, int height, glm::dvec3* origin, glm::dvec3* direction) const;
  void validate() const;
};

} // namespace lao
