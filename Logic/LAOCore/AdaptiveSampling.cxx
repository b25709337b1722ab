#include "LAOCore/AdaptiveSampling.h"

#include <algorithm>
#include <cmath>

namespace lao {

using namespace multires;

void adaptiveSamples(const PackedVolume& pv, const glm::vec3& o, const glm::vec3& dir, float t0, float delta,
                     int M, std::vector<AdaptiveSample>* out) {
  out->clear();
  const glm::ivec3 nb = pv.pyramid().blockCounts();
  int m = 0, entry = -1, stride = 1; // entry: first grid index past the current block
  float prevT = t0;
  while (true) {
    const float t = t0 + static_cast<float>(m) * delta;
    if (m >= entry && m < M) {
      // Entering a block: its level gives the stride; the slab test gives where the ray leaves it.
      const glm::vec3 p = o + t * dir;
      const glm::ivec3 b =
          glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
      stride = 1 << pv.levelAt(p);
      float exit = 1e30f;
      for (int a = 0; a < 3; ++a) {
        if (dir[a] > 0.0f)
          exit = std::min(exit, ((b[a] + 1) * kBlockSize - 0.5f - o[a]) / dir[a]);
        else if (dir[a] < 0.0f)
          exit = std::min(exit, (b[a] * kBlockSize - 0.5f - o[a]) / dir[a]);
      }
      entry = std::max(m + 1, static_cast<int>(std::floor((exit - t0) / delta)) + 1);
    }
    const int next = std::min({m + stride, entry, M});
    AdaptiveSample s;
    s.t = t;
    s.before = m == 0 ? 0.0f : 0.5f * (t - prevT);
    s.after = m == M ? 0.0f : 0.5f * static_cast<float>(next - m) * delta;
    out->push_back(s);
    if (m == M) break;
    prevT = t;
    m = next;
  }
}

} // namespace lao
