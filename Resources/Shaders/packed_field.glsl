// The packed multiresolution field in GLSL (included by lao_packed.comp and raycast.comp): PackedVolume's
// textures and its interblock interpolation (PackedVolume::blend, general formula; the C++ fast paths give
// the same values). Needs MultiresConstants.h included first.

layout(binding = 0) uniform isampler3D atlas;        // R16I HU samples
layout(binding = 1) uniform usampler3D forwardIndex; // RGBA16UI per block: atlas offset, level value
layout(binding = 2) uniform usampler3D reverseIndex; // RGBA16UI per 4^3 cell: block, packed level/cell
layout(binding = 3) uniform isampler3D blockValues;  // R16I per block: constant of an unstored block
uniform ivec3 dims;   // CT grid
uniform ivec3 blocks; // block counts

const int BS = LAO_BLOCK_SIZE;

int levelValue(ivec3 b) { return int(texelFetch(forwardIndex, b, 0).a); }
// Storage level 0..4, or LAO_EMPTY_LEVEL for a block that is not in the atlas.
int storageLevel(int v) { return v == LAO_EMPTY_LEVEL ? LAO_EMPTY_LEVEL : (v & 15); }
bool isEmptyLevel(int v) { return v == LAO_EMPTY_LEVEL || (v & LAO_EMPTY_FLAG) != 0; }
float spacingOf(int L) { return float(BS) / float(BS >> (L == LAO_EMPTY_LEVEL ? LAO_LEVEL_COUNT - 1 : L)); }

// The atlas in LAO_ATLAS_PARTS textures along z (GLPackedTextures): part p holds z from p * atlasPartDepth.
#ifndef LAO_ATLAS_PARTS
#define LAO_ATLAS_PARTS 1
#endif
#if LAO_ATLAS_PARTS > 1
layout(binding = 6) uniform isampler3D atlas1;
layout(binding = 7) uniform isampler3D atlas2;
layout(binding = 8) uniform isampler3D atlas3;
uniform int atlasPartDepth;
int atlasTexel(ivec3 t) {
  int p = t.z / atlasPartDepth;
  ivec3 q = ivec3(t.xy, t.z - p * atlasPartDepth);
  if (p == 0) return texelFetch(atlas, q, 0).r;
  if (p == 1) return texelFetch(atlas1, q, 0).r;
  if (p == 2) return texelFetch(atlas2, q, 0).r;
  return texelFetch(atlas3, q, 0).r;
}
#else
int atlasTexel(ivec3 t) { return texelFetch(atlas, t, 0).r; }
#endif

float atlasValue(ivec3 b, ivec3 s) { return float(atlasTexel(ivec3(texelFetch(forwardIndex, b, 0).rgb) + s)); }

// Trilinear interpolation inside a block of n > 1 samples per edge: the first of the 8 samples around q and
// the fractions; cornerProduct(k, fr) is corner k's weight (k: x bit 0, y bit 1, z bit 2).
void sampleCell(ivec3 bc, int L, vec3 q, out ivec3 s0, out vec3 fr) {
  float f = spacingOf(L);
  vec3 s = (q - vec3(bc * BS) + 0.5) / f - 0.5;
  s0 = clamp(ivec3(floor(s)), ivec3(0), ivec3((BS >> L) - 2));
  fr = s - vec3(s0);
}
float cornerProduct(int k, vec3 fr) {
  return ((k & 1) == 1 ? fr.x : 1.0 - fr.x) * ((k & 2) == 2 ? fr.y : 1.0 - fr.y) * ((k & 4) == 4 ? fr.z : 1.0 - fr.z);
}
ivec3 cornerOffset(int k) { return ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1); }

float trilinearIn(ivec3 bc, int L, vec3 q) {
  if ((BS >> L) == 1) return atlasValue(bc, ivec3(0));
  ivec3 s0;
  vec3 fr;
  sampleCell(bc, L, q, s0, fr);
  float v = 0.0;
  for (int k = 0; k < 8; ++k) {
    float wk = cornerProduct(k, fr);
    if (wk != 0.0) v += wk * atlasValue(bc, s0 + cornerOffset(k));
  }
  return v;
}

// Weight of dual-cell corner c at p (per axis: 1 inside its hull, a ramp across the gap to the
// neighbour's hull), and p clamped into the corner block's hull (q).
float cornerWeight(vec3 p, int c, ivec3 bc[8], int lev[8], out vec3 q) {
  float w = 1.0;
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
  return w;
}

// PackedVolume::blend's weights at p (general formula; its fast paths give the same values): the 8 blocks
// of p's dual cell with their storage levels, each one's normalised weight and p clamped into its hull.
// Returns false where no weight is positive (cannot happen with hulls inside blocks; guards the division).
bool blendWeights(vec3 pIn, out ivec3 bc[8], out int lev[8], out float w[8], out vec3 q[8]) {
  vec3 p = clamp(pIn, vec3(0.0), vec3(dims - 1));
  ivec3 b0 = ivec3(floor((p + 0.5) / float(BS) - 0.5));
  for (int c = 0; c < 8; ++c) {
    bc[c] = clamp(b0 + cornerOffset(c), ivec3(0), blocks - 1);
    lev[c] = storageLevel(levelValue(bc[c]));
  }
  float wsum = 0.0;
  for (int c = 0; c < 8; ++c) {
    w[c] = max(0.0, cornerWeight(p, c, bc, lev, q[c]));
    wsum += w[c];
  }
  if (wsum <= 0.0) return false;
  for (int c = 0; c < 8; ++c) w[c] /= wsum;
  return true;
}

ivec3 ownBlock(vec3 p) { return clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1); }

float blend(vec3 p) {
  ivec3 bc[8];
  int lev[8];
  float w[8];
  vec3 q[8];
  if (!blendWeights(p, bc, lev, w, q)) return float(texelFetch(blockValues, ownBlock(p), 0).r);
  float sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    if (w[c] <= 0.0) continue;
    if (lev[c] == LAO_EMPTY_LEVEL) sum += w[c] * float(texelFetch(blockValues, bc[c], 0).r);
    else sum += w[c] * trilinearIn(bc[c], lev[c], q[c]);
  }
  return sum;
}

int levelAt(vec3 p) {
  ivec3 b = clamp(ivec3(floor((p + 0.5) / float(BS))), ivec3(0), blocks - 1);
  int L = storageLevel(levelValue(b));
  return L == LAO_EMPTY_LEVEL ? LAO_LEVEL_COUNT - 1 : L;
}


#ifdef LAO_PACKED_LIGHT
// The same blend over the light atlas (PackedVolume::sampleField).
layout(binding = 4) uniform sampler3D atlasLightTex; // RGBA16F per atlas texel (texelFetch)
layout(binding = 5) uniform sampler3D blockLightTex; // RGBA16F per block (blocks not in the atlas)

#if LAO_ATLAS_PARTS > 1
layout(binding = 9) uniform sampler3D atlasLightTex1; // the light atlas in the atlas's parts
layout(binding = 10) uniform sampler3D atlasLightTex2;
layout(binding = 11) uniform sampler3D atlasLightTex3;
vec3 lightTexel(ivec3 t) {
  int p = t.z / atlasPartDepth;
  ivec3 q = ivec3(t.xy, t.z - p * atlasPartDepth);
  if (p == 0) return texelFetch(atlasLightTex, q, 0).rgb;
  if (p == 1) return texelFetch(atlasLightTex1, q, 0).rgb;
  if (p == 2) return texelFetch(atlasLightTex2, q, 0).rgb;
  return texelFetch(atlasLightTex3, q, 0).rgb;
}
#else
vec3 lightTexel(ivec3 t) { return texelFetch(atlasLightTex, t, 0).rgb; }
#endif

vec3 lightValue(ivec3 b, ivec3 s) { return lightTexel(ivec3(texelFetch(forwardIndex, b, 0).rgb) + s); }

vec3 trilinearLightIn(ivec3 bc, int L, vec3 q) {
  if ((BS >> L) == 1) return lightValue(bc, ivec3(0));
  ivec3 s0;
  vec3 fr;
  sampleCell(bc, L, q, s0, fr);
  vec3 v = vec3(0.0);
  for (int k = 0; k < 8; ++k) {
    float wk = cornerProduct(k, fr);
    if (wk != 0.0) v += wk * lightValue(bc, s0 + cornerOffset(k));
  }
  return v;
}

vec3 blendLight(vec3 p) {
  ivec3 bc[8];
  int lev[8];
  float w[8];
  vec3 q[8];
  if (!blendWeights(p, bc, lev, w, q)) return texelFetch(blockLightTex, ownBlock(p), 0).rgb;
  vec3 sum = vec3(0.0);
  for (int c = 0; c < 8; ++c) {
    if (w[c] <= 0.0) continue;
    if (lev[c] == LAO_EMPTY_LEVEL) sum += w[c] * texelFetch(blockLightTex, bc[c], 0).rgb;
    else sum += w[c] * trilinearLightIn(bc[c], lev[c], q[c]);
  }
  return sum;
}
#endif
