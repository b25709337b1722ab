#version 430 core
// LAO on the packed multiresolution layout, one ray direction per dispatch, accumulated with Eq. 9.
// Mirrors PackedLAO's exact method (Logic/Core/PackedLAO.cxx, PackedVolume::blend, adaptiveSamples):
// interblock interpolation at every sample, steps of 2^L base steps in a level-L block, blocks entered at
// their first base-grid sample, extents split at the sample (Eq. 6), emission (Eq. 8).
// mode 0: one invocation per atlas texel (reverse index); mode 1: one per block, for the blocks that are
// not in the atlas (light at the block centre).
#include "MultiresConstants.h"

layout(local_size_x = LAO_LAO_GROUP_X, local_size_y = LAO_LAO_GROUP_Y, local_size_z = LAO_LAO_GROUP_Z) in;

layout(binding = 0) uniform isampler3D atlas;        // R16I HU samples
layout(binding = 1) uniform usampler3D forwardIndex; // RGBA16UI per block: atlas offset, level value
layout(binding = 2) uniform usampler3D reverseIndex; // RGBA16UI per 4^3 cell: block, packed level/cell
layout(binding = 3) uniform isampler3D blockValues;  // R16I per block: constant of an unstored block
layout(std430, binding = 0) readonly buffer Tau { float tau[]; };          // optical depth per Delta_0 per HU
layout(std430, binding = 1) readonly buffer Emission { vec4 emission[]; }; // c_E per HU
layout(rgba32f, binding = 0) uniform image3D atlasLight;
layout(rgba32f, binding = 1) uniform image3D blockLight;

uniform int mode;
uniform ivec3 dims;        // CT grid
uniform ivec3 blocks;      // block counts
uniform int huLo;
uniform int tableSize;     // entries in tau (HU range + 1 spare)
uniform vec3 dir;          // index units per mm
uniform float offsetA, radiusR, delta, invUnit;
uniform float weight, keep, add;
uniform int clipCount;
uniform vec4 clip[LAO_MAX_CLIP_PLANES];

const int BS = LAO_BLOCK_SIZE;

int levelValue(ivec3 b) { return int(texelFetch(forwardIndex, b, 0).a); }
// Storage level 0..4, or LAO_EMPTY_LEVEL for a block that is not in the atlas.
int storageLevel(int v) { return v == LAO_EMPTY_LEVEL ? LAO_EMPTY_LEVEL : (v & 15); }
bool isEmptyLevel(int v) { return v == LAO_EMPTY_LEVEL || (v & LAO_EMPTY_FLAG) != 0; }
float spacingOf(int L) { return float(BS) / float(BS >> (L == LAO_EMPTY_LEVEL ? LAO_LEVEL_COUNT - 1 : L)); }

float atlasValue(ivec3 b, ivec3 s) { return float(texelFetch(atlas, ivec3(texelFetch(forwardIndex, b, 0).rgb) + s, 0).r); }

float trilinearIn(ivec3 bc, int L, vec3 q) {
  int n = BS >> L;
  if (n == 1) return atlasValue(bc, ivec3(0));
  float f = spacingOf(L);
  vec3 s = (q - vec3(bc * BS) + 0.5) / f - 0.5;
  ivec3 s0 = clamp(ivec3(floor(s)), ivec3(0), ivec3(n - 2));
  vec3 fr = s - vec3(s0);
  float v = 0.0;
  for (int k = 0; k < 8; ++k) {
    ivec3 o = ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    float wk = (o.x == 1 ? fr.x : 1.0 - fr.x) * (o.y == 1 ? fr.y : 1.0 - fr.y) * (o.z == 1 ? fr.z : 1.0 - fr.z);
    if (wk != 0.0) v += wk * atlasValue(bc, s0 + o);
  }
  return v;
}

// PackedVolume::blend (general formula; its fast paths give the same values).
float blend(vec3 pIn) {
  vec3 p = clamp(pIn, vec3(0.0), vec3(dims - 1));
  ivec3 b0 = ivec3(floor((p + 0.5) / float(BS) - 0.5));
  ivec3 bc[8];
  int lev[8];
  for (int c = 0; c < 8; ++c) {
    bc[c] = clamp(b0 + ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), ivec3(0), blocks - 1);
    lev[c] = storageLevel(levelValue(bc[c]));
  }
  float sum = 0.0, wsum = 0.0;
  for (int c = 0; c < 8; ++c) {
    float w = 1.0;
    vec3 q;
    float f = spacingOf(lev[c]);
    for (int a = 0; a < 3; ++a) {
      int bit = (c >> a) & 1, other = c ^ (1 << a);
      float lo = float(bc[c][a] * BS) + 0.5 * f - 0.5, hi = float(bc[c][a] * BS + BS) - 0.5 * f - 0.5;
      q[a] = clamp(p[a], lo, hi);
      if (bc[c][a] == bc[other][a]) {
        w *= bit == 1 ? 0.0 : 1.0;
        continue;
      }
      float fo = spacingOf(lev[other]);
      float gapLo = bit == 1 ? float(bc[other][a] * BS + BS) - 0.5 * fo - 0.5 : hi;
      float gapHi = bit == 1 ? lo : float(bc[other][a] * BS) + 0.5 * fo - 0.5;
      float t = clamp((p[a] - gapLo) / (gapHi - gapLo), 0.0, 1.0);
      w *= bit == 1 ? t : 1.0 - t;
    }
    if (w <= 0.0) continue;
    wsum += w;
    if (lev[c] == LAO_EMPTY_LEVEL) sum += w * float(texelFetch(blockValues, bc[c], 0).r);
    else sum += w * trilinearIn(bc[c], lev[c], q);
  }
  if (wsum <= 0.0) {
    ivec3 b = clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1);
    return float(texelFetch(blockValues, b, 0).r);
  }
  return sum / wsum;
}

int levelAt(vec3 p) {
  ivec3 b = clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1);
  int L = storageLevel(levelValue(b));
  return L == LAO_EMPTY_LEVEL ? LAO_LEVEL_COUNT - 1 : L;
}

// A_k at voxel position x (PackedLAO::directionalLight).
vec3 directionalLight(vec3 x) {
  float tExit = radiusR;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) tExit = min(tExit, (float(dims[a] - 1) - x[a]) / dir[a]);
    else if (dir[a] < 0.0) tExit = min(tExit, -x[a] / dir[a]);
  }
  for (int i = 0; i < clipCount; ++i) {
    float at0 = dot(clip[i].xyz, x) + clip[i].w, dn = dot(clip[i].xyz, dir);
    if (at0 < 0.0) return vec3(1.0); // the voxel itself is removed
    if (dn < 0.0) tExit = min(tExit, -at0 / dn);
  }
  float inv = 1.0 / (radiusR - offsetA);
  float T = 1.0, ambient = 0.0, lsum = 0.0;
  vec3 glow = vec3(0.0);
  int M = max(1, int(round((radiusR - offsetA) / delta)));
  int m = 0, entry = -1, stride = 1;
  float prevT = offsetA;
  for (;;) { // adaptiveSamples
    float t = offsetA + float(m) * delta;
    if (m >= entry && m < M) {
      vec3 p = x + t * dir;
      ivec3 b = clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1);
      stride = 1 << levelAt(p);
      float exitT = 1e30;
      for (int a = 0; a < 3; ++a) {
        if (dir[a] > 0.0) exitT = min(exitT, (float((b[a] + 1) * BS) - 0.5 - x[a]) / dir[a]);
        else if (dir[a] < 0.0) exitT = min(exitT, (float(b[a] * BS) - 0.5 - x[a]) / dir[a]);
      }
      entry = max(m + 1, int(floor((exitT - offsetA) / delta)) + 1);
    }
    int next = min(min(m + stride, entry), M);
    float before = m == 0 ? 0.0 : 0.5 * (t - prevT);
    float after = m == M ? 0.0 : 0.5 * float(next - m) * delta;
    if (t > tExit + 1e-4) break; // the rest of the ray runs through empty space
    float h = blend(x + t * dir) - float(huLo);
    int e = clamp(int(h), 0, tableSize - 2);
    float f = clamp(h - float(e), 0.0, 1.0);
    float depth = mix(tau[e], tau[e + 1], f);
    float l = (before + after) * inv;
    T *= exp(-depth * before * invUnit);
    ambient += l * T;
    glow += (l * T) * mix(emission[e].rgb, emission[e + 1].rgb, f);
    lsum += l;
    T *= exp(-depth * after * invUnit);
    if (T < 1e-6) break;
    if (m == M) break;
    prevT = t;
    m = next;
  }
  return vec3(ambient + T * max(0.0, 1.0 - lsum)) + glow;
}

void main() {
  ivec3 id = ivec3(gl_GlobalInvocationID);
  if (mode == 0) {
    ivec3 size = imageSize(atlasLight);
    if (any(greaterThanEqual(id, size))) return;
    uvec4 r = texelFetch(reverseIndex, id / LAO_CELL_SIZE, 0);
    if (r.a == uint(LAO_UNUSED_CELL)) return;
    int L = int(r.a & 15u);
    ivec3 cell = ivec3(int((r.a >> 4) & 3u), int((r.a >> 6) & 3u), int((r.a >> 8) & 3u));
    ivec3 local = cell * LAO_CELL_SIZE + id % LAO_CELL_SIZE;
    if (any(greaterThanEqual(local, ivec3(BS >> L)))) return; // 2^3 / 1^3 blocks fill part of a cell
    vec3 x = vec3(ivec3(r.rgb) * BS) + (vec3(local) + 0.5) * spacingOf(L) - 0.5;
    vec4 old = imageLoad(atlasLight, id);
    imageStore(atlasLight, id, vec4(keep * old.rgb + add * weight * directionalLight(x), 1.0));
  } else {
    if (any(greaterThanEqual(id, blocks))) return;
    if (levelValue(id) != LAO_EMPTY_LEVEL) return;
    vec3 x = vec3(id * BS) + 7.5;
    vec4 old = imageLoad(blockLight, id);
    imageStore(blockLight, id, vec4(keep * old.rgb + add * weight * directionalLight(x), 1.0));
  }
}
