#version 430 core
// Front-to-back ray casting into an RGBA32F image, one invocation per pixel. Mirrors renderWith()
// (Logic/LAOCore/RendererCore.h): same camera model, clip planes, jittered sample grid, opacity correction, LAO
// as the ambient term (Eq. 2), emission, Blinn-Phong headlight, early ray termination. With LAO_PACKED
// (defined by the C++ side) it samples the packed multiresolution layout like PackedSource in exact mode:
// interblock interpolation of CT and light, steps of 2^L base steps in a level-L block but never past the
// next block's first grid sample, empty blocks skipped.
#include "MultiresConstants.h"

layout(local_size_x = LAO_RENDER_GROUP_X, local_size_y = LAO_RENDER_GROUP_Y, local_size_z = 1) in;

#ifdef LAO_PACKED
#define LAO_PACKED_LIGHT 1
#include "packed_field.glsl"
#else
layout(binding = 0) uniform isampler3D volume; // R16I HU
layout(binding = 1) uniform sampler3D light;   // RGBA32F incident light (texelFetch, manual trilinear)
uniform ivec3 dims;
#endif
layout(std430, binding = 0) readonly buffer Table { vec4 colorTau[]; };     // rgb, optical depth per step
layout(std430, binding = 1) readonly buffer Emission { vec4 emission[]; };  // c_E per HU
layout(rgba32f, binding = 0) uniform writeonly image2D image;

uniform int huLo;
uniform int tableSize;
uniform ivec2 size;
uniform int orthographic;
uniform vec3 camPosition, camForward, camRight, camUp;
uniform float parallelScale, tanHalfAngle;
uniform mat3 toIndexDir;       // transpose(direction) / spacing, per axis
uniform vec3 originIndex;      // physicalToIndex(0): index of the LPS origin
uniform mat3 indexToPhysDir;   // direction (for gradients)
uniform vec3 invSpacing;
uniform float stepLength;      // mm
uniform int shading;           // LAO_SHADING_* (lao::Shading)
uniform int addEmission;
uniform float ka, kd, ks, specularPower, laoNorm, exposure, terminationOpacity;
uniform int quadraticLight; // RenderSettings::quadraticLight
uniform int jitter;         // RenderSettings::jitter
uniform vec3 background;
uniform int planeCount;
uniform vec3 planeNormal[LAO_MAX_CLIP_PLANES];
uniform vec3 planeOrigin[LAO_MAX_CLIP_PLANES];

#ifdef LAO_PACKED
float hu(vec3 p) { return blend(p); }
vec3 lightAt(vec3 p) { return blendLight(p); }
// PackedSource::advance: base-grid steps to the next sample, and whether this one is in an empty block.
int advance(vec3 o, vec3 di, float t, float stepLen, out bool skip) {
  vec3 p = o + t * di;
  ivec3 b = clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1);
  float exitT = 1e30;
  for (int a = 0; a < 3; ++a) {
    if (di[a] > 0.0) exitT = min(exitT, (float((b[a] + 1) * BS) - 0.5 - o[a]) / di[a]);
    else if (di[a] < 0.0) exitT = min(exitT, (float(b[a] * BS) - 0.5 - o[a]) / di[a]);
  }
  int entry = int(floor(exitT / stepLen)) + 1, n = int(round(t / stepLen));
  int toNext = max(1, entry - n);
  skip = isEmptyLevel(levelValue(b));
  return skip ? toNext : min(toNext, 1 << levelAt(p));
}
#else
float fetch(ivec3 c) { return float(texelFetch(volume, c, 0).r); }
float hu(vec3 p) {
  ivec3 c0 = min(ivec3(p), dims - 2);
  vec3 f = p - vec3(c0);
  float c00 = mix(fetch(c0), fetch(c0 + ivec3(1, 0, 0)), f.x);
  float c10 = mix(fetch(c0 + ivec3(0, 1, 0)), fetch(c0 + ivec3(1, 1, 0)), f.x);
  float c01 = mix(fetch(c0 + ivec3(0, 0, 1)), fetch(c0 + ivec3(1, 0, 1)), f.x);
  float c11 = mix(fetch(c0 + ivec3(0, 1, 1)), fetch(c0 + ivec3(1, 1, 1)), f.x);
  return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}
vec3 lightAt(vec3 p) {
  ivec3 c0 = min(ivec3(p), dims - 2);
  vec3 f = p - vec3(c0);
  vec3 c00 = mix(texelFetch(light, c0, 0).rgb, texelFetch(light, c0 + ivec3(1, 0, 0), 0).rgb, f.x);
  vec3 c10 = mix(texelFetch(light, c0 + ivec3(0, 1, 0), 0).rgb, texelFetch(light, c0 + ivec3(1, 1, 0), 0).rgb, f.x);
  vec3 c01 = mix(texelFetch(light, c0 + ivec3(0, 0, 1), 0).rgb, texelFetch(light, c0 + ivec3(1, 0, 1), 0).rgb, f.x);
  vec3 c11 = mix(texelFetch(light, c0 + ivec3(0, 1, 1), 0).rgb, texelFetch(light, c0 + ivec3(1, 1, 1), 0).rgb, f.x);
  return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}
int advance(vec3 o, vec3 di, float t, float stepLen, out bool skip) {
  skip = false;
  return 1;
}
#endif

// RendererCore.h's lightAt(): one trilinear read, or the mean of eight at +-1/2 voxel per axis.
vec3 filteredLight(vec3 p) {
  if (quadraticLight == 0) return lightAt(p);
  vec3 sum = vec3(0.0), hi = vec3(dims - 1);
  for (int c = 0; c < 8; ++c) {
    vec3 o = vec3((c & 1) != 0 ? 0.5 : -0.5, (c & 2) != 0 ? 0.5 : -0.5, (c & 4) != 0 ? 0.5 : -0.5);
    sum += lightAt(clamp(p + o, vec3(0.0), hi));
  }
  return 0.125 * sum;
}

// Renderer.h's renderJitter(): the same integer hash.
float renderJitter(ivec2 px) {
  uint h = uint(px.x) * 0x9E3779B1u ^ uint(px.y) * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return float(h >> 8) * (1.0 / 16777216.0);
}

// LookupTable::lookup: clamp to the table, lerp between integer HU.
void lookup(float h, out vec4 ct, out vec3 e) {
  float t = clamp(h - float(huLo), 0.0, float(tableSize - 1));
  int i = int(t);
  int j = min(i + 1, tableSize - 1);
  float f = t - float(i);
  ct = mix(colorTau[i], colorTau[j], f);
  e = mix(emission[i].rgb, emission[j].rgb, f);
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, size))) return;
  // Camera::ray: the pixel centre; the view height spans [-1, 1].
  float aspect = float(size.x) / float(size.y);
  float u = ((float(px.x) + 0.5) / float(size.x) * 2.0 - 1.0) * aspect;
  float v = 1.0 - (float(px.y) + 0.5) / float(size.y) * 2.0;
  vec3 o, dir;
  if (orthographic != 0) {
    o = camPosition + camRight * (u * parallelScale) + camUp * (v * parallelScale);
    dir = camForward;
  } else {
    o = camPosition;
    dir = normalize(camForward + camRight * (u * tanHalfAngle) + camUp * (v * tanHalfAngle));
  }
  if (jitter != 0) o += dir * (renderJitter(px) * stepLength);
  vec3 oi = toIndexDir * o + originIndex, di = toIndexDir * dir;
  float t0 = -1e30, t1 = 1e30;
  bool hit = true;
  for (int a = 0; a < 3; ++a) { // slab test against [0, d-1] in index space
    float hi = float(dims[a] - 1);
    if (abs(di[a]) < 1e-12) {
      if (oi[a] < 0.0 || oi[a] > hi) hit = false;
      continue;
    }
    float ta = -oi[a] / di[a], tb = (hi - oi[a]) / di[a];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  for (int i = 0; i < planeCount; ++i) { // keep dot(o + t dir - origin, n) >= 0
    float dn = dot(dir, planeNormal[i]), c = dot(o - planeOrigin[i], planeNormal[i]);
    if (abs(dn) < 1e-12) hit = hit && c >= 0.0;
    else if (dn > 0.0) t0 = max(t0, -c / dn);
    else t1 = min(t1, -c / dn);
  }
  t0 = max(t0, 0.0);
  vec3 color = vec3(0.0);
  float alpha = 0.0;
  if (hit && t0 <= t1) {
    vec3 view = -dir;
    for (float n = ceil(t0 / stepLength); n * stepLength <= t1;) {
      float t = n * stepLength;
      vec3 p = oi + t * di;
      bool skip;
      int k = advance(oi, di, t, stepLength, skip);
      n += float(k);
      if (skip || any(lessThan(p, vec3(0.0))) || any(greaterThan(p, vec3(dims - 1)))) continue;
      vec4 ct;
      vec3 e;
      lookup(hu(p), ct, e);
      if (ct.a <= 0.0) continue;
      float a = 1.0 - exp(-ct.a * float(k)); // extent k steps
      vec3 c = ct.rgb, rgb = c, A = vec3(1.0);
      bool useLAO = shading == LAO_SHADING_LAO || shading == LAO_SHADING_LAO_PHONG;
      bool usePhong = shading == LAO_SHADING_PHONG || shading == LAO_SHADING_LAO_PHONG;
      if (useLAO) A = exposure * filteredLight(p);
      if (usePhong) {
        // The gradient from the HU at the eight corners p +- 1/2 voxel, as the CPU renderer
        // (RendererCore.h, shadeSample): per axis the mean difference over one voxel.
        vec3 hi = vec3(dims - 1), gi = vec3(0.0);
        for (int k = 0; k < 8; ++k) {
          vec3 o = vec3((k & 1) != 0 ? 0.5 : -0.5, (k & 2) != 0 ? 0.5 : -0.5, (k & 4) != 0 ? 0.5 : -0.5);
          gi += 0.5 * o * hu(clamp(p + o, vec3(0.0), hi));
        }
        vec3 grad = indexToPhysDir * (gi * invSpacing);
        float len = length(grad);
        float ndl = len > 1e-6 ? abs(dot(grad / len, view)) : 1.0;
        float spec = len > 1e-6 ? ks * pow(ndl, specularPower) : 0.0;
        rgb = shading == LAO_SHADING_PHONG ? c * (ka + kd * ndl) + spec
                                           : c * A * ((ka + kd * ndl) * laoNorm) + spec;
      } else if (useLAO) {
        rgb = c * A;
      }
      if (addEmission != 0) rgb += e;
      color += (1.0 - alpha) * a * rgb;
      alpha += (1.0 - alpha) * a;
      if (alpha >= terminationOpacity) break;
    }
  }
  color += (1.0 - alpha) * background;
  imageStore(image, px, vec4(color, 1.0));
}
