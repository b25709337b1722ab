#pragma once
// Private to the CPU renderers: the ray loop and the shading of one sample (Eq. 1, 2), shared by the
// full-resolution renderer and the packed multiresolution one through a Source (what to sample and how
// far to step).
#include "LAOCore/Classification.h"
#include "LAOCore/Parallel.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Sampling.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

namespace lao {

// Ray parameter interval [t0, t1] inside the index box [0, d-1]^3 (slab method in index space).
inline bool clipToBox(const glm::dvec3& o, const glm::dvec3& dir, const glm::ivec3& d, double* t0,
                      double* t1) {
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

struct RenderContext {
  RenderContext(const Geometry& g, const VolumeProperty& vp, const LAOParameters& params, HURange range,
                const RenderSettings& s)
      : table(makeRenderTable(vp, params, range)) {
    useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
    usePhong = s.shading == Shading::Phong || s.shading == Shading::LAOPhong;
    addEmission = s.emission && params.emission.enabled;
    step = s.stepFactor * std::min({g.spacing.x, g.spacing.y, g.spacing.z});
    const double unit = opacityUnitDistance(params, g);
    // Optical depth per render step, -ln(1 - alpha) * step / Delta_0 (Sec. 4.2's opacity correction).
    for (RenderSample& e : table.values)
      e.colorOpacity.a = static_cast<float>(-std::log(std::max(1e-7, 1.0 - e.colorOpacity.a)) * step / unit);
    for (const ClipPlane& c : params.clipPlanes) planes.push_back({glm::normalize(c.normal), c.origin});
    ka = static_cast<float>(vp.ambient), kd = static_cast<float>(vp.diffuse),
    ks = static_cast<float>(vp.specular), sp = static_cast<float>(vp.specularPower);
    laoNorm = 1.0f / std::max(1e-6f, ka + kd);
    exposure = static_cast<float>(s.exposure);
    indexToPhysDir = glm::mat3(g.direction);
    invSpacing = glm::vec3(1.0 / g.spacing);
  }
  struct Plane {
    glm::dvec3 n, o;
  };
  LookupTable<RenderSample> table; // color, optical depth per render step, emission
  std::vector<Plane> planes;
  bool useLAO, usePhong, addEmission;
  double step;
  float ka, kd, ks, sp, laoNorm, exposure;
  glm::mat3 indexToPhysDir; // gradients: index space -> physical
  glm::vec3 invSpacing;
};

// Full-resolution source: trilinear everywhere, one base step per sample.
struct FullResSource {
  const Volume& ct;
  const LightVolume* light;
  float hu(const glm::vec3& p) const { return trilinear<std::int16_t, float>(ct, p); }
  glm::vec3 incident(const glm::vec3& p) const { return trilinear<glm::vec3, glm::vec3>(*light, p); }
  // Base-grid steps to the next sample and whether the current one is skipped (empty space).
  int advance(const glm::vec3&, const glm::vec3&, double, double, bool* skip) const {
    *skip = false;
    return 1;
  }
};

// The ray's parameter interval [*t0, *t1] (mm from o along the unit dir) inside the volume's index box and
// the kept half-spaces of the clip planes; false when it misses.
inline bool rayInterval(const Geometry& g, const RenderContext& ctx, const glm::dvec3& o,
                        const glm::dvec3& dir, double* t0, double* t1) {
  *t0 = -1e300;
  *t1 = 1e300;
  bool hit = clipToBox(g.physicalToIndex(o), glm::transpose(g.direction) * dir / g.spacing, g.dims, t0, t1);
  for (const RenderContext::Plane& p : ctx.planes) { // keep dot(o + t dir - p.o, n) >= 0
    const double dn = glm::dot(dir, p.n), c = glm::dot(o - p.o, p.n);
    if (std::abs(dn) < 1e-12)
      hit = hit && c >= 0.0;
    else if (dn > 0.0)
      *t0 = std::max(*t0, -c / dn);
    else
      *t1 = std::min(*t1, -c / dn);
  }
  *t0 = std::max(*t0, 0.0);
  return hit && *t0 <= *t1;
}

// The color of one sample at index position p with TF color c (Eq. 2): LAO incident light as the ambient
// term, or Blinn-Phong with a two-sided headlight (the gradient from eight corner reads), or both; view =
// -ray direction. The light at p as RenderSettings::quadraticLight says: one trilinear read, or the mean of
// eight at
// +-1/2 voxel per axis (clamped to the grid: the border repeats).
template <typename Source>
glm::vec3 lightAt(const Source& src, const glm::ivec3& d, bool quadratic, const glm::vec3& p) {
  if (!quadratic) return src.incident(p);
  glm::vec3 sum(0.0f);
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 o((c & 1) ? 0.5f : -0.5f, (c & 2) ? 0.5f : -0.5f, (c & 4) ? 0.5f : -0.5f);
    sum += src.incident(glm::clamp(p + o, glm::vec3(0.0f), glm::vec3(d - 1)));
  }
  return 0.125f * sum;
}

template <typename Source>
glm::vec3 shadeSample(const Source& src, const glm::ivec3& d, const RenderContext& ctx,
                      const RenderSettings& s, const glm::vec3& p, const glm::vec3& c,
                      const glm::vec3& view) {
  glm::vec3 A(1.0f);
  if (ctx.useLAO) A = ctx.exposure * lightAt(src, d, s.quadraticLight, p);
  if (ctx.usePhong) {
    // The gradient from the HU at the eight corners p +- 1/2 voxel (those of the quadratic light read, so
    // the VTK shading reads them once for both): per axis the mean difference over one voxel. Index space
    // -> physical; two-sided headlight.
    glm::vec3 gi(0.0f);
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 o((k & 1) ? 0.5f : -0.5f, (k & 2) ? 0.5f : -0.5f, (k & 4) ? 0.5f : -0.5f);
      gi += 0.5f * o * src.hu(glm::clamp(p + o, glm::vec3(0.0f), glm::vec3(d - 1))); // +-1/4 of each
    }
    const glm::vec3 grad = ctx.indexToPhysDir * (gi * ctx.invSpacing);
    const float len = glm::length(grad);
    const float ndl = len > 1e-6f ? std::abs(glm::dot(grad / len, view)) : 1.0f;
    const float spec = len > 1e-6f ? ctx.ks * std::pow(ndl, ctx.sp) : 0.0f; // headlight: H = L = V
    return s.shading == Shading::Phong ? c * (ctx.ka + ctx.kd * ndl) + spec
                                       : c * A * ((ctx.ka + ctx.kd * ndl) * ctx.laoNorm) + spec; // (ours)
  }
  if (ctx.useLAO) return c * A; // LAO replaces the ambient term of Eq. 2
  return c;
}

template <typename Source>
RGBImage renderWith(const Source& src, const Geometry& g, const RenderContext& ctx, const Camera& camera,
                    const RenderSettings& s, RenderStats* stats) {
  const glm::ivec3 d = g.dims;
  const glm::dmat3 toIndexDir = glm::transpose(g.direction);
  const double step = ctx.step;
  RGBImage img(s.width, s.height);
  std::atomic<long> samples{0};
  parallelFor(s.height, s.threads ? s.threads : defaultThreadCount(), nullptr, [&](long y) {
    long local = 0;
    for (int x = 0; x < s.width; ++x) {
      glm::dvec3 o, dir;
      camera.ray(x, static_cast<int>(y), s.width, s.height, &o, &dir);
      if (s.jitter) o += dir * (static_cast<double>(renderJitter(x, static_cast<int>(y))) * step);
      double t0, t1;
      glm::vec3 color(0.0f);
      float alpha = 0.0f;
      if (rayInterval(g, ctx, o, dir, &t0, &t1)) {
        // Samples on the grid t = n * step from the (jittered) origin: the packed source counts base steps.
        const glm::vec3 oi(g.physicalToIndex(o)), di(toIndexDir * dir / g.spacing);
        const glm::vec3 view(-dir);
        for (double n = std::ceil(t0 / step); n * step <= t1;) {
          const double t = n * step;
          const glm::vec3 p = oi + static_cast<float>(t) * di;
          bool skip = false;
          const int k = src.advance(oi, di, t, step, &skip);
          n += k;
          if (skip || !insideIndexBox(d, p)) continue;
          ++local;
          const RenderSample e = ctx.table.lookup(src.hu(p));
          if (e.colorOpacity.a <= 0.0f) continue;
          const float a = 1.0f - std::exp(-e.colorOpacity.a * static_cast<float>(k)); // extent k steps
          glm::vec3 rgb = shadeSample(src, d, ctx, s, p, glm::vec3(e.colorOpacity), view);
          if (ctx.addEmission) rgb += e.emission;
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
