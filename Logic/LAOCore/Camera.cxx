#include "LAOCore/Camera.h"

#include "LAOCore/Error.h"

#include <algorithm>
#include <cmath>

namespace lao {

namespace {
const char* const kViews[] = {"anterior", "posterior", "left", "right", "superior", "inferior"};
}

ViewPreset parseViewPreset(const std::string& s) {
  for (int i = 0; i < 6; ++i)
    if (s == kViews[i]) return static_cast<ViewPreset>(i);
  throw Error(cat("view '", s, "': expected anterior, posterior, left, right, superior or inferior"));
}

const char* toString(ViewPreset v) {
  return kViews[static_cast<int>(v)];
}

namespace {
// The preset's direction towards the camera and its view-up, LPS.
void viewAxes(ViewPreset view, glm::dvec3* toCameraOut, glm::dvec3* upOut) {
  glm::dvec3 toCamera(0.0, -1.0, 0.0), up(0.0, 0.0, 1.0); // LPS: -y is anterior, +x is left, +z is superior
  switch (view) {
  case ViewPreset::Anterior:
    toCamera = {0, -1, 0};
    break;
  case ViewPreset::Posterior:
    toCamera = {0, 1, 0};
    break;
  case ViewPreset::Left:
    toCamera = {1, 0, 0};
    break;
  case ViewPreset::Right:
    toCamera = {-1, 0, 0};
    break;
  case ViewPreset::Superior:
    toCamera = {0, 0, 1}, up = {0, -1, 0};
    break;
  case ViewPreset::Inferior:
    toCamera = {0, 0, -1}, up = {0, -1, 0};
    break;
  }
  *toCameraOut = toCamera;
  *upOut = up;
}

glm::dvec3 boxCorner(const Geometry& g, const glm::ivec3& lo, const glm::ivec3& hi, int c) {
  return g.indexToPhysical(glm::dvec3((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z));
}
} // namespace

Camera Camera::fromView(ViewPreset view, const Geometry& g, Projection projection) {
  return fromView(view, g, projection, glm::ivec3(0), g.dims - 1);
}

Camera Camera::fromView(ViewPreset view, const Geometry& g, Projection projection, const glm::ivec3& boxLo,
                        const glm::ivec3& boxHi) {
  // Bounding box corners in LPS give the centre and the radius of the bounding sphere.
  glm::dvec3 lo(1e300), hi(-1e300);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p = boxCorner(g, boxLo, boxHi, c);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(1e-6, 0.5 * glm::length(hi - lo));
  glm::dvec3 toCamera, up;
  viewAxes(view, &toCamera, &up);
  Camera c;
  c.projection = projection;
  c.focalPoint = centre;
  c.viewUp = up;
  c.parallelScale = radius;
  const double distance = radius / std::sin(glm::radians(c.viewAngle / 2.0));
  c.position = centre + toCamera * distance;
  return c;
}

Camera Camera::fitBox(ViewPreset view, const Geometry& g, Projection projection, const glm::ivec3& lo,
                      const glm::ivec3& hi, double aspect, double margin, double zoom) {
  Camera c = fromView(view, g, projection, lo, hi); // direction, up and centre
  const glm::dvec3 forward = glm::normalize(c.focalPoint - c.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.viewUp)), up = glm::cross(right, forward);
  const double grow = (1.0 + margin) / std::max(zoom, 1e-6);
  double halfW = 1e-6, halfH = 1e-6, distance = 0.0;
  const double t = std::tan(glm::radians(c.viewAngle / 2.0));
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 d = boxCorner(g, lo, hi, k) - c.focalPoint;
    const double x = std::abs(glm::dot(d, right)) * grow, y = std::abs(glm::dot(d, up)) * grow;
    const double z = glm::dot(d, forward); // > 0: behind the focal plane
    halfW = std::max(halfW, x);
    halfH = std::max(halfH, y);
    // Perspective: the corner's ray from the camera stays inside the frustum at its own depth.
    distance = std::max({distance, y / t - z, x / (t * aspect) - z});
  }
  c.parallelScale = std::max(halfH, halfW / aspect);
  if (projection == Projection::Perspective) c.position = c.focalPoint - forward * std::max(distance, 1e-3);
  return c;
}

void Camera::validate() const {
  const glm::dvec3 f = focalPoint - position;
  if (glm::length(f) < 1e-9) throw Error("camera position equals the focal point: expected a view direction");
  if (glm::length(glm::cross(f, viewUp)) < 1e-9 * glm::length(f) * glm::length(viewUp))
    throw Error("camera view-up is parallel to the view direction: expected a perpendicular up vector");
  if (projection == Projection::Perspective && !(viewAngle > 0.0 && viewAngle < 180.0))
    throw Error(cat("camera view angle ", viewAngle, " degrees: expected (0, 180)"));
  if (projection == Projection::Orthographic && !(parallelScale > 0.0))
    throw Error(cat("camera parallel scale ", parallelScale, " mm: expected > 0"));
}

void Camera::ray(int x, int y, int width, int height, glm::dvec3* origin, glm::dvec3* direction) const {
  const glm::dvec3 forward = glm::normalize(focalPoint - position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, viewUp));
  const glm::dvec3 up = glm::cross(right, forward);
  // Normalised device coordinates of the pixel centre; the view height spans [-1, 1].
  const double aspect = static_cast<double>(width) / height;
  const double u = ((x + 0.5) / width * 2.0 - 1.0) * aspect;
  const double v = 1.0 - (y + 0.5) / height * 2.0;
  if (projection == Projection::Orthographic) {
    *origin = position + right * (u * parallelScale) + up * (v * parallelScale);
    *direction = forward;
  } else {
    const double h = std::tan(glm::radians(viewAngle / 2.0));
    *origin = position;
    *direction = glm::normalize(forward + right * (u * h) + up * (v * h));
  }
}

} // namespace lao
