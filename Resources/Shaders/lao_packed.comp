#version 430 core
// LAO on the packed multiresolution layout, directions firstDir .. firstDir + dirCount - 1 per dispatch,
// summed in float and stored once into the RGBA16F light atlas with Eq. 9.
// Mirrors PackedLAO's exact method (Logic/LAOCore/PackedLAO.cxx, PackedVolume::blend, adaptiveSamples):
// interblock interpolation at every sample, steps of 2^L base steps in a level-L block, blocks entered at
// their first base-grid sample, extents split at the sample (Eq. 6), emission (Eq. 8).
// mode LAO_PACKED_MODE_ATLAS: one invocation per atlas texel (reverse index); LAO_PACKED_MODE_BLOCKS: one
// per block, for the blocks that are not in the atlas (light at the block centre).
#include "MultiresConstants.h"

layout(local_size_x = LAO_LAO_GROUP_X, local_size_y = LAO_LAO_GROUP_Y, local_size_z = LAO_LAO_GROUP_Z) in;

layout(std430, binding = 0) readonly buffer Tau { float tau[]; };          // optical depth per Delta_0 per HU
layout(std430, binding = 1) readonly buffer Emission { vec4 emission[]; }; // c_E per HU
layout(std430, binding = 2) readonly buffer Directions { vec4 dirWeight[]; }; // index units per mm, w_k
layout(std430, binding = 3) readonly buffer Tiles { uint tiles[]; }; // region updates: tile indices
layout(rgba16f, binding = 0) uniform image3D atlasLight; // part 0 of LAO_ATLAS_PARTS (packed_field.glsl)
layout(rgba16f, binding = 1) uniform image3D blockLight;
uniform ivec3 atlasSize; // texels, all parts

uniform int mode;

uniform int huLo;
uniform int tableSize;     // entries in tau (HU range + 1 spare)
uniform int firstDir, dirCount;
uniform float offsetA, radiusR; // a, R (mm)
uniform int steps;              // M: base steps from a to R (LAOSetup::steps)
uniform float delta;            // Delta (LAOSetup::step)
uniform float invLength;        // 1 / (R - a): l_i = s_i / (R - a)
uniform float invUnit;          // 1 / Delta_0
uniform float keep, add; // Eq. 9 over the whole dispatch: k0 / k1 and 1 / k1
// LAO_TILES_ALL: every texel (or block) of the mode; LAO_TILES_LISTED: those of the work-group tiles listed
// in `tiles` (a region update, the same arithmetic per texel); LAO_TILES_RESET: those set to light 1.
uniform int tileMode;
uniform int tileCount;

#include "packed_field.glsl"
#include "clip_planes.glsl"

#if LAO_ATLAS_PARTS > 1
layout(rgba16f, binding = 2) uniform image3D atlasLight1;
layout(rgba16f, binding = 3) uniform image3D atlasLight2;
layout(rgba16f, binding = 4) uniform image3D atlasLight3;
int partOf(inout ivec3 t) {
  int p = t.z / atlasPartDepth;
  t.z -= p * atlasPartDepth;
  return p;
}
vec4 loadLight(ivec3 t) {
  int p = partOf(t);
  if (p == 0) return imageLoad(atlasLight, t);
  if (p == 1) return imageLoad(atlasLight1, t);
  if (p == 2) return imageLoad(atlasLight2, t);
  return imageLoad(atlasLight3, t);
}
void storeLight(ivec3 t, vec4 v) {
  int p = partOf(t);
  if (p == 0) imageStore(atlasLight, t, v);
  else if (p == 1) imageStore(atlasLight1, t, v);
  else if (p == 2) imageStore(atlasLight2, t, v);
  else imageStore(atlasLight3, t, v);
}
#else
vec4 loadLight(ivec3 t) { return imageLoad(atlasLight, t); }
void storeLight(ivec3 t, vec4 v) { imageStore(atlasLight, t, v); }
#endif

// A removed point this far (index units, a box) from the kept region is never read: the renderer's blends
// read texels within one block of a sample. It keeps light 1, as PackedLAO leaves the points it skips.
const float kRemovedReach = float(BS);

// A_k at voxel position x (PackedLAO::directionalLight).
vec3 directionalLight(vec3 texel, vec3 dir) {
  vec3 x = projectToKept(texel); // a removed texel takes the light of its projection onto the cut
  float tExit = radiusR;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) tExit = min(tExit, (float(dims[a] - 1) - x[a]) / dir[a]);
    else if (dir[a] < 0.0) tExit = min(tExit, -x[a] / dir[a]);
  }
  for (int i = 0; i < clipCount; ++i) {
    float at0 = dot(clip[i].xyz, x) + clip[i].w, dn = dot(clip[i].xyz, dir);
    if (dn < 0.0) tExit = min(tExit, -at0 / dn);
  }
  float T = 1.0, ambient = 0.0, lsum = 0.0;
  vec3 glow = vec3(0.0);
  int M = steps;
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
    float l = (before + after) * invLength;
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

// sum_k w_k A_k over this dispatch's directions.
vec3 weightedLight(vec3 x) {
  vec3 sum = vec3(0.0);
  for (int k = firstDir; k < firstDir + dirCount; ++k)
    sum += dirWeight[k].w * directionalLight(x, dirWeight[k].xyz);
  return sum;
}

// The invocation's texel (atlas mode) or block (blocks mode) in a grid of `size`, whole or tile by tile.
ivec3 invocation(ivec3 size) {
  if (tileMode == LAO_TILES_ALL) return ivec3(gl_GlobalInvocationID);
  uint t = gl_WorkGroupID.y * uint(LAO_MAX_TILES_PER_ROW) + gl_WorkGroupID.x;
  if (t >= uint(tileCount)) return size; // past the list: nothing
  ivec3 g = ivec3(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z), n = (size + g - 1) / g;
  uint i = tiles[t];
  ivec3 tile = ivec3(int(i % uint(n.x)), int((i / uint(n.x)) % uint(n.y)), int(i / uint(n.x * n.y)));
  return tile * g + ivec3(gl_LocalInvocationID);
}

// Eq. 9 at one texel or block whose rays start at x.
vec4 accumulated(vec4 old, vec3 x) {
  if (tileMode == LAO_TILES_RESET || (clipped(x) && !nearKept(x, kRemovedReach))) return vec4(1.0);
  return vec4(keep * old.rgb + add * weightedLight(x), 1.0);
}

void main() {
  if (mode == LAO_PACKED_MODE_ATLAS) {
    ivec3 size = atlasSize;
    ivec3 id = invocation(size);
    if (any(greaterThanEqual(id, size))) return;
    uvec4 r = texelFetch(reverseIndex, id / LAO_CELL_SIZE, 0);
    if (r.a == uint(LAO_UNUSED_CELL)) return;
    int L = int(r.a & 15u);
    ivec3 cell = ivec3(int((r.a >> 4) & 3u), int((r.a >> 6) & 3u), int((r.a >> 8) & 3u));
    ivec3 local = cell * LAO_CELL_SIZE + id % LAO_CELL_SIZE;
    if (any(greaterThanEqual(local, ivec3(BS >> L)))) return; // 2^3 / 1^3 blocks fill part of a cell
    vec3 x = vec3(ivec3(r.rgb) * BS) + (vec3(local) + 0.5) * spacingOf(L) - 0.5;
    storeLight(id, accumulated(loadLight(id), x));
  } else { // LAO_PACKED_MODE_BLOCKS
    ivec3 id = invocation(blocks);
    if (any(greaterThanEqual(id, blocks))) return;
    if (levelValue(id) != LAO_EMPTY_LEVEL) return;
    vec3 x = vec3(id * BS) + 7.5;
    imageStore(blockLight, id, accumulated(imageLoad(blockLight, id), x));
  }
}
