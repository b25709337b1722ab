#include "Renderer.h"

#include "Classification.h"
#include "Parallel.h"
#include "Sampling.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace lao {

namespace {
const char* const kShading[] = {"none", "lao", "phong", "lao+phong"};

// Ray parameter interval [t0, t1] inside the index box [0, d-1]^3 (slab method in index space).
bool clipToBox(const glm::dvec3& o, const glm::dvec3& dir, const glm::ivec3& d, double* t0, double* t1) {
  for (int a = 0; a < 3; ++a) {
    const double hi = d[a] - 1;
    if (std::abs(dir[a]) < 1e-12) {
      if (o[a] < 0.0 || o[a] > hi) return false;
      continue;
    }
    double ta = (0.0 - o[a]) / dir[a], tb = (hi - o[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
  return *t0 <= *t1;
}
} // namespace

Shading parseShading(const std::string& s) {
  for (int i = 0; i < 4; ++i)
    if (s == kShading[i]) return static_cast<Shading>(i);
  throw Error(cat("shading '", s, "': expected none, lao, phong or lao+phong"));
}

const char* toString(Shading s) {
  return kShading[static_cast<int>(s)];
}

void RenderSettings::validate() const {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error(cat("image size ", width, "x", height, ": expected 1 to 16384 pixels per side"));
  if (!(stepFactor >= 0.01 && stepFactor <= 4.0))
    throw Error(cat("render stepFactor ", stepFactor, ": expected [0.01, 4]"));
  if (!(exposure > 0.0 && exposure <= 100.0)) throw Error(cat("exposure ", exposure, ": expected (0, 100]"));
  if (!(terminationOpacity > 0.0 && terminationOpacity <= 1.0))
    throw Error(cat("terminationOpacity ", terminationOpacity, ": expected (0, 1]"));
}

RGBImage renderVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& params,
                      const LightVolume* light, const Camera& camera, const RenderSettings& s,
                      RenderStats* stats) {
  const Geometry& g = ct.geometry;
  g.validate("render input volume");
  vp.validate();
  params.validate();
  camera.validate();
  s.validate();
  const glm::ivec3 d = ct.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2)
    throw Error(
        cat("render input volume is ", d.x, "x", d.y, "x", d.z, ": expected at least 2 voxels per axis"));
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  const bool usePhong = s.shading == Shading::Phong || s.shading == Shading::LAOPhong;
  if (useLAO && (!light || !light->geometry.sameGrid(g) || light->voxels.size() != ct.voxels.size()))
    throw Error(cat("shading '", toString(s.shading), "' needs an LAO light volume on the CT grid (",
                    light ? "the given one has another grid" : "none given", ")"));

  const double spacingMin = std::min({g.spacing.x, g.spacing.y, g.spacing.z});
  const double step = s.stepFactor * spacingMin;
  // Opacity correction for the render step (Sec. 4.2, standard rule), folded into the table.
  LookupTable<RenderSample> table = makeRenderTable(vp, params, scalarRange(ct));
  const float exponent = static_cast<float>(step / opacityUnitDistance(params, g));
  for (RenderSample& e : table.values) e.colorOpacity.a = 1.0f - std::pow(1.0f - e.colorOpacity.a, exponent);
  const bool addEmission = s.emission && params.emission.enabled;

  struct Plane {
    glm::dvec3 n, o;
  };
  std::vector<Plane> planes;
  for (const ClipPlane& c : params.clipPlanes) planes.push_back({glm::normalize(c.normal), c.origin});

  const glm::dmat3 toIndexDir = glm::transpose(g.direction);
  const glm::vec3 invSpacing(1.0 / g.spacing);
  const glm::mat3 dirF(g.direction);
  const float ka = static_cast<float>(vp.ambient), kd = static_cast<float>(vp.diffuse),
              ks = static_cast<float>(vp.specular), sp = static_cast<float>(vp.specularPower);
  const float laoNorm = 1.0f / std::max(1e-6f, ka + kd);
  const float exposure = static_cast<float>(s.exposure);

  RGBImage img(s.width, s.height);
  std::atomic<long> samples{0};
  parallelFor(s.height, s.threads ? s.threads : defaultThreadCount(), nullptr, [&](long y) {
    long local = 0;
    for (int x = 0; x < s.width; ++x) {
      glm::dvec3 o, dir;
      camera.ray(x, static_cast<int>(y), s.width, s.height, &o, &dir);
      double t0 = -1e300, t1 = 1e300;
      bool hit = clipToBox(g.physicalToIndex(o), toIndexDir * dir / g.spacing, d, &t0, &t1);
      for (const Plane& p : planes) { // keep dot(o + t dir - p.o, n) >= 0
        const double dn = glm::dot(dir, p.n), c = glm::dot(o - p.o, p.n);
        if (std::abs(dn) < 1e-12)
          hit = hit && c >= 0.0;
        else if (dn > 0.0)
          t0 = std::max(t0, -c / dn);
        else
          t1 = std::min(t1, -c / dn);
      }
      t0 = std::max(t0, 0.0);
      glm::vec3 color(0.0f);
      float alpha = 0.0f;
      if (hit && t0 <= t1) {
        // Samples on the global grid t = n * step, so neighbouring pixels sample consistently.
        const glm::vec3 oi(g.physicalToIndex(o)), di(toIndexDir * dir / g.spacing);
        const glm::vec3 view(-dir);
        for (double t = std::ceil(t0 / step) * step; t <= t1; t += step) {
          const glm::vec3 p = oi + static_cast<float>(t) * di;
          if (!insideIndexBox(d, p)) continue;
          ++local;
          const RenderSample e = table.lookup(trilinear<std::int16_t, float>(ct, p));
          const float a = e.colorOpacity.a;
          if (a <= 0.0f) continue;
          const glm::vec3 c(e.colorOpacity);
          glm::vec3 rgb = c;
          glm::vec3 A(1.0f);
          if (useLAO) A = exposure * trilinear<glm::vec3, glm::vec3>(*light, p);
          if (usePhong) {
            // Central differences in index space -> physical gradient; two-sided headlight.
            auto hu = [&](glm::vec3 q) {
              return trilinear<std::int16_t, float>(ct, glm::clamp(q, glm::vec3(0.0f), glm::vec3(d - 1)));
            };
            const glm::vec3 gi(hu(p + glm::vec3(1, 0, 0)) - hu(p - glm::vec3(1, 0, 0)),
                               hu(p + glm::vec3(0, 1, 0)) - hu(p - glm::vec3(0, 1, 0)),
                               hu(p + glm::vec3(0, 0, 1)) - hu(p - glm::vec3(0, 0, 1)));
            const glm::vec3 grad = dirF * (gi * 0.5f * invSpacing);
            const float len = glm::length(grad);
            const float ndl = len > 1e-6f ? std::abs(glm::dot(grad / len, view)) : 1.0f;
            const float spec = len > 1e-6f ? ks * std::pow(ndl, sp) : 0.0f; // headlight: H = L = V
            rgb = s.shading == Shading::Phong ? c * (ka + kd * ndl) + spec
                                              : c * A * ((ka + kd * ndl) * laoNorm) + spec; // (ours)
          } else if (useLAO) {
            rgb = c * A; // LAO replaces the ambient term of Eq. 2
          }
          if (addEmission) rgb += e.emission;
          color += (1.0f - alpha) * a * rgb;
          alpha += (1.0f - alpha) * a;
          if (alpha >= s.terminationOpacity) break;
        }
      }
      color += (1.0f - alpha) * glm::vec3(s.background);
      std::uint8_t* px = img.pixel(x, static_cast<int>(y));
      for (int c = 0; c < 3; ++c)
        px[c] = static_cast<std::uint8_t>(std::lround(std::clamp(color[c], 0.0f, 1.0f) * 255.0f));
    }
    samples += local;
  });
  if (stats) stats->samples = static_cast<double>(samples.load());
  return img;
}

} // namespace lao
