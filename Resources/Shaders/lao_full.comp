#version 430 core
// LAO over the full-resolution volume, one ray direction per dispatch, accumulated with Eq. 9.
// Mirrors LAOReference::trace() (Logic/LAOCore/LAOReference.cxx): Eq. 6 with Eq. 8, sample extents split at
// the sample, trilinear HU with the upper corner clamped, table lerp, empty space outside the volume and
// the kept half-spaces, early exit at T < 1e-6.
#include "MultiresConstants.h"

layout(local_size_x = LAO_LAO_GROUP_X, local_size_y = LAO_LAO_GROUP_Y, local_size_z = LAO_LAO_GROUP_Z) in;

layout(binding = 0) uniform isampler3D volume; // R16I HU, texelFetch only
layout(std430, binding = 0) readonly buffer HalfT { float halfT[]; };      // per HU from huLo (+1 spare)
layout(std430, binding = 1) readonly buffer Emission { vec4 emission[]; }; // c_E per HU (+1 spare)
layout(std430, binding = 2) readonly buffer Tiles { uint tiles[]; };       // region updates: tile indices
layout(rgba32f, binding = 0) uniform image3D light;                          // incident light, Eq. 9

uniform ivec3 dims;
uniform int huLo;
uniform int samples;       // M + 1 (LAOSetup::samplesPerRay)
uniform vec3 firstOffset;  // index-space offset of the sample at t = a
uniform vec3 stepVec;      // index-space step Delta (LAOSetup::step along the direction)
uniform float lInner;      // l_i of interior samples (LAOSetup::lightPerStep)
uniform float weight;      // w_k of this direction (Eq. 7)
uniform float keep;        // (k - 1) / k
uniform float add;         // 1 / k
// LAO_TILES_ALL: one invocation per voxel of the grid; LAO_TILES_LISTED: per voxel of the workgroup tiles
// listed in `tiles` (a region update, the same arithmetic per voxel); LAO_TILES_RESET: those tiles set to
// light 1 (zero directions), as a new pass starts.
uniform int tileMode;
uniform int tileCount;

#include "clip_planes.glsl"

float fetch(ivec3 c) { return float(texelFetch(volume, c, 0).r); }

float trilinear(vec3 p) {
  ivec3 c0 = min(ivec3(p), dims - 2);
  vec3 f = p - vec3(c0);
  float c00 = mix(fetch(c0), fetch(c0 + ivec3(1, 0, 0)), f.x);
  float c10 = mix(fetch(c0 + ivec3(0, 1, 0)), fetch(c0 + ivec3(1, 1, 0)), f.x);
  float c01 = mix(fetch(c0 + ivec3(0, 0, 1)), fetch(c0 + ivec3(1, 0, 1)), f.x);
  float c11 = mix(fetch(c0 + ivec3(0, 1, 1)), fetch(c0 + ivec3(1, 1, 1)), f.x);
  return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}

// Samples 0..n-1 lie inside the volume and the kept half-spaces (a convex region holding the voxel).
int insideCount(vec3 q) {
  float mMax = float(samples - 1);
  for (int a = 0; a < 3; ++a) {
    if (q[a] < 0.0 || q[a] > float(dims[a] - 1)) return 0;
    float v = stepVec[a];
    if (v > 0.0) mMax = min(mMax, (float(dims[a] - 1) - q[a]) / v);
    else if (v < 0.0) mMax = min(mMax, -q[a] / v);
  }
  for (int i = 0; i < clipCount; ++i) {
    float at0 = dot(clip[i].xyz, q) + clip[i].w, dn = dot(clip[i].xyz, stepVec);
    if (dn < 0.0) mMax = min(mMax, -at0 / dn);
    else if (at0 < 0.0) return 0;
  }
  return mMax < 0.0 ? 0 : int(mMax) + 1;
}

ivec3 voxel() {
  if (tileMode == LAO_TILES_ALL) return ivec3(gl_GlobalInvocationID);
  uint t = gl_WorkGroupID.y * uint(LAO_MAX_TILES_PER_ROW) + gl_WorkGroupID.x;
  if (t >= uint(tileCount)) return dims; // past the list: no voxel
  ivec3 size = ivec3(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z), n = (dims + size - 1) / size;
  uint i = tiles[t];
  ivec3 tile = ivec3(int(i % uint(n.x)), int((i / uint(n.x)) % uint(n.y)), int(i / uint(n.x * n.y)));
  return tile * size + ivec3(gl_LocalInvocationID);
}

void main() {
  ivec3 v = voxel();
  if (any(greaterThanEqual(v, dims))) return;
  if (tileMode == LAO_TILES_RESET) {
    imageStore(light, v, vec4(1.0));
    return;
  }
  vec3 A;
  // A removed voxel within one voxel of the kept region takes the light of its projection onto the cut
  // (LAOReference's voxel runs), so the light stays continuous across the cut face.
  bool removed = clipped(vec3(v)) && !nearKept(vec3(v), 1.0);
  if (removed) {
    A = vec3(1.0); // removed and away from the cut: never read, unoccluded like the CPU reference
  } else {
    vec3 q = (clipped(vec3(v)) ? projectToKept(vec3(v)) : vec3(v)) + firstOffset;
    int n = insideCount(q);
    float T = 1.0, ambient = 0.0, lsum = 0.0;
    vec3 glow = vec3(0.0);
    vec3 p = q;
    for (int m = 0; m < n; ++m, p += stepVec) {
      float t = trilinear(p) - float(huLo);
      int e = int(t);
      float f = t - float(e);
      float h = mix(halfT[e], halfT[e + 1], f);
      float w = (m == 0 || m == samples - 1) ? 0.5 * lInner : lInner;
      if (m > 0) T *= h;
      ambient += w * T;
      glow += (w * T) * mix(emission[e].rgb, emission[e + 1].rgb, f);
      lsum += w;
      if (m < samples - 1) T *= h;
      if (T < 1e-6) break;
    }
    A = vec3(ambient + T * max(0.0, 1.0 - lsum)) + glow;
    A *= weight;
  }
  vec4 old = imageLoad(light, v);
  vec3 next = removed ? vec3(1.0) : keep * old.rgb + add * A;
  imageStore(light, v, vec4(next, 1.0));
}
