// Clip planes of a cropped-mode LAO pass in index space (included by lao_full.comp and lao_packed.comp):
// the GPU's copy of lao::removedByClip, nearKept and projectToKept (Logic/LAOCore/Classification.cxx), fed the
// same planes (lao::laoClipPlanesInIndexSpace through LAOSetup::clipIndex); GLTests holds the two together.
// Needs MultiresConstants.h included first.

uniform int clipCount;
uniform vec4 clip[LAO_MAX_CLIP_PLANES]; // keep dot(xyz, ijk) + w >= 0

// Outside some kept half-space.
bool clipped(vec3 p) {
  for (int i = 0; i < clipCount; ++i)
    if (dot(clip[i].xyz, p) + clip[i].w < 0.0) return true;
  return false;
}

// Whether the box of half-width `reach` (index units) around p meets every kept half-space.
bool nearKept(vec3 p, float reach) {
  for (int i = 0; i < clipCount; ++i) {
    vec3 n = clip[i].xyz;
    if (dot(n, p) + clip[i].w + reach * (abs(n.x) + abs(n.y) + abs(n.z)) < 0.0) return false;
  }
  return true;
}

// Where a removed point takes its light: its projection onto the kept region (alternating projections for
// several planes), so light stays continuous across a cut face. Kept points stay where they are.
vec3 projectToKept(vec3 p) {
  for (int pass = 0; pass < 3; ++pass)
    for (int i = 0; i < clipCount; ++i) {
      vec3 n = clip[i].xyz;
      float at = dot(n, p) + clip[i].w;
      if (at < 0.0) p -= (at / dot(n, n)) * n * 1.0001;
    }
  return p;
}
