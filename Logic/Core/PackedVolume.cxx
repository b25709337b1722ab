#include "PackedVolume.h"

#include "Parallel.h"

#include <algorithm>
#include <cmath>

namespace lao {

using namespace multires;

namespace {
// std::lround for values of int16 range, inline (the libm call dominated the field reconstruction): half away
// from zero.
inline std::int16_t roundToInt16(float v) {
  const int t = static_cast<int>(v); // towards zero; the rest is exact in float
  const float rest = v - static_cast<float>(t);
  return static_cast<std::int16_t>(t + (rest >= 0.5f) - (rest <= -0.5f));
}

constexpr int kSlotCells = (kBlockSize / kCellSize) * (kBlockSize / kCellSize) * (kBlockSize / kCellSize);

// Morton code (2 bits per axis) -> cell position inside a 16^3 slot.
glm::ivec3 mortonCell(int m) {
  glm::ivec3 c(0);
  for (int bit = 0; bit < 2; ++bit) {
    c.x |= ((m >> (3 * bit)) & 1) << bit;
    c.y |= ((m >> (3 * bit + 1)) & 1) << bit;
    c.z |= ((m >> (3 * bit + 2)) & 1) << bit;
  }
  return c;
}
} // namespace

PackedVolume::PackedVolume(const BlockPyramid& pyramid, const std::vector<std::uint8_t>& levels)
    : pyramid_(&pyramid) {
  const int nb = pyramid.blockCount();
  if (static_cast<int>(levels.size()) != nb)
    throw Error(cat("packing: ", levels.size(), " block levels for ", nb, " blocks"));
  std::vector<int> order;
  for (int b = 0; b < nb; ++b) {
    if (levels[b] == kEmptyLevel) continue;
    const bool flagged = (levels[b] & kEmptyFlag) != 0;
    if ((!flagged && levels[b] > kCoarsestNonEmpty) || (flagged && storageLevel(levels[b]) >= kLevels))
      throw Error(cat("packing: block ", b, " has level ", int(levels[b]), ", expected 0 to ",
                      kCoarsestNonEmpty, ", ", kEmptyFlag, " + 0 to ", kLevels - 1, " (empty, stored) or ",
                      kEmptyLevel, " (empty)"));
    order.push_back(b);
  }
  // Largest blocks first: a running cell counter then stays aligned to every block's size (buddy allocation).
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return storageLevel(levels[a]) < storageLevel(levels[b]); });
  std::vector<int> firstCell(nb, -1);
  long cells = 0;
  for (int b : order) {
    firstCell[b] = static_cast<int>(cells);
    const int n = std::max(1, samplesPerEdge(storageLevel(levels[b])) / kCellSize); // 2^3, 1^3: a whole cell
    cells += n * n * n;
  }
  const long slots = std::max(1L, (cells + kSlotCells - 1) / kSlotCells);
  glm::ivec3 grid;
  grid.x = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(slots)) - 1e-9));
  grid.y = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(slots) / grid.x) - 1e-9));
  grid.z = static_cast<int>((slots + static_cast<long>(grid.x) * grid.y - 1) /
                            (static_cast<long>(grid.x) * grid.y));
  atlas_ = grid * kBlockSize;
  if (atlas_.x > 65535 || atlas_.y > 65535 || atlas_.z > 65535)
    throw Error(
        cat("packing: atlas of ", atlas_.x, "x", atlas_.y, "x", atlas_.z, " texels exceeds 16-bit offsets"));

  assignLarge(data_, static_cast<std::size_t>(atlas_.x) * atlas_.y * atlas_.z, std::int16_t(0));
  forward_.assign(nb, {0, 0, 0, static_cast<std::uint16_t>(kEmptyLevel)});
  blockValue_.resize(nb);
  const glm::ivec3 cg = cellCount();
  reverse_.assign(static_cast<std::size_t>(cg.x) * cg.y * cg.z, {0, 0, 0, LAO_UNUSED_CELL});
  for (int b = 0; b < nb; ++b) blockValue_[b] = pyramid.level(b, kLevels - 1)[0];
  blockValueF_.assign(blockValue_.begin(), blockValue_.end());
  // Blocks whose neighbours (26, or fewer at the volume edge) are stored at the same level.
  const glm::ivec3 nbc = pyramid.blockCounts();
  uniform_.assign(nb, 0);
  for (int b = 0; b < nb; ++b) {
    const int L = levels[b] == kEmptyLevel ? -1 : storageLevel(levels[b]);
    bool same = L >= 0;
    const glm::ivec3 c = pyramid.blockCoord(b);
    for (int dz = -1; dz <= 1 && same; ++dz)
      for (int dy = -1; dy <= 1 && same; ++dy)
        for (int dx = -1; dx <= 1 && same; ++dx) {
          const glm::ivec3 q = glm::clamp(c + glm::ivec3(dx, dy, dz), glm::ivec3(0), nbc - 1);
          const int o = levels[pyramid.blockIndex(q)];
          same = o != kEmptyLevel && storageLevel(o) == L;
        }
    uniform_[b] = same;
  }
  for (int b : order) {
    const int L = storageLevel(levels[b]), n = samplesPerEdge(L);
    const int slot = firstCell[b] / kSlotCells;
    const glm::ivec3 slotOrigin =
        glm::ivec3(slot % grid.x, (slot / grid.x) % grid.y, slot / (grid.x * grid.y)) * kBlockSize;
    const glm::ivec3 origin = slotOrigin + mortonCell(firstCell[b] % kSlotCells) * kCellSize;
    forward_[b] = {static_cast<std::uint16_t>(origin.x), static_cast<std::uint16_t>(origin.y),
                   static_cast<std::uint16_t>(origin.z), static_cast<std::uint16_t>(levels[b])};
    const std::int16_t* src = pyramid.level(b, L);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        std::copy_n(
            src + (z * n + y) * n, n,
            data_.begin() +
                ((static_cast<std::size_t>(origin.z + z) * atlas_.y + origin.y + y) * atlas_.x + origin.x));
    const glm::ivec3 bc = pyramid.blockCoord(b);
    const int nc = std::max(1, n / kCellSize);
    for (int z = 0; z < nc; ++z)
      for (int y = 0; y < nc; ++y)
        for (int x = 0; x < nc; ++x) {
          const glm::ivec3 c = origin / kCellSize + glm::ivec3(x, y, z);
          reverse_[(static_cast<std::size_t>(c.z) * cg.y + c.y) * cg.x + c.x] = {
              static_cast<std::uint16_t>(bc.x), static_cast<std::uint16_t>(bc.y),
              static_cast<std::uint16_t>(bc.z), static_cast<std::uint16_t>(L | x << 4 | y << 6 | z << 8)};
        }
  }
}

bool PackedVolume::texelPosition(const glm::ivec3& t, glm::vec3* voxel, int* block) const {
  const glm::ivec3 c = t / kCellSize, cg = cellCount();
  const auto& e = reverse_[(static_cast<std::size_t>(c.z) * cg.y + c.y) * cg.x + c.x];
  if (e[3] == LAO_UNUSED_CELL) return false;
  const int L = e[3] & 15;
  const glm::ivec3 cell((e[3] >> 4) & 3, (e[3] >> 6) & 3, (e[3] >> 8) & 3);
  const glm::ivec3 bc(e[0], e[1], e[2]);
  const glm::ivec3 local = cell * kCellSize + t % kCellSize;
  if (glm::any(glm::greaterThanEqual(local, glm::ivec3(samplesPerEdge(L)))))
    return false; // 2^3 / 1^3 in a cell
  const float f = static_cast<float>(kBlockSize) / samplesPerEdge(L);
  *voxel = glm::vec3(bc * kBlockSize) + (glm::vec3(local) + 0.5f) * f - 0.5f;
  *block = pyramid_->blockIndex(bc);
  return true;
}

int PackedVolume::levelAt(const glm::vec3& p) const {
  const glm::ivec3 n = pyramid_->blockCounts();
  const glm::ivec3 b =
      glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), n - 1);
  const int L = level(pyramid_->blockIndex(b));
  return L == kEmptyLevel ? kLevels - 1 : L;
}

// The blend of the (up to) 8 blocks whose centres surround p. Along each axis a block's weight is 1 inside
// its sample hull and ramps linearly to 0 across the gap to the neighbour's hull; the product over the axes
// is normalised by the sum over the 8 blocks. With every block at level 0 the gaps are one voxel wide and
// the weights are exactly trilinear; where neighbours differ in level it is continuous, not exactly the
// block's own trilinear near its hull's edge.
template <typename T, typename Get>
T PackedVolume::blend(const glm::vec3& pIn, const std::vector<T>& blockField, Get get) const {
  const glm::ivec3 nb = pyramid_->blockCounts();
  const glm::ivec3 d = pyramid_->geometry().dims;
  const glm::vec3 p = glm::clamp(pIn, glm::vec3(0.0f), glm::vec3(d - 1));
  auto spacing = [](int L) {
    return static_cast<float>(kBlockSize) / samplesPerEdge(L == kEmptyLevel ? kLevels - 1 : L);
  };
  auto trilinearIn = [&](int block, const glm::ivec3& bc, int L, const glm::vec3& q) {
    const int n = samplesPerEdge(L);
    if (n == 1) return get(block, glm::ivec3(0));
    const float f = spacing(L);
    const glm::vec3 s = (q - glm::vec3(bc * kBlockSize) + 0.5f) / f - 0.5f;
    const glm::ivec3 s0 = glm::clamp(glm::ivec3(glm::floor(s)), glm::ivec3(0), glm::ivec3(n - 2));
    const glm::vec3 fr = s - glm::vec3(s0);
    T v{};
    for (int k = 0; k < 8; ++k) {
      const glm::ivec3 o(k & 1, (k >> 1) & 1, (k >> 2) & 1);
      const float wk = (o.x ? fr.x : 1 - fr.x) * (o.y ? fr.y : 1 - fr.y) * (o.z ? fr.z : 1 - fr.z);
      if (wk != 0.0f) v += wk * get(block, s0 + o);
    }
    return v;
  };
  // Fast path: a block whose 26 neighbours share its level is, inside its hull, its own trilinear field.
  {
    const glm::ivec3 bc =
        glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
    const int block = pyramid_->blockIndex(bc);
    if (uniform_[block]) {
      const int L = level(block);
      const float h = 0.5f * spacing(L) - 0.5f;
      const glm::vec3 lo = glm::vec3(bc * kBlockSize) + h,
                      hi = glm::vec3(bc * kBlockSize) + (kBlockSize - 1.0f) - h;
      if (glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi)))
        return trilinearIn(block, bc, L, p);
    }
  }
  const glm::ivec3 b0 = glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize) - 0.5f));
  int idx[8], lev[8];
  glm::ivec3 bc[8];
  for (int c = 0; c < 8; ++c) {
    bc[c] = glm::clamp(b0 + glm::ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), glm::ivec3(0), nb - 1);
    idx[c] = pyramid_->blockIndex(bc[c]);
    lev[c] = level(idx[c]);
  }
  // Fast path: with all 8 blocks at one level, inside a block's hull the blend is that block's trilinear.
  if (lev[0] != kEmptyLevel && std::all_of(lev + 1, lev + 8, [&](int l) { return l == lev[0]; })) {
    const glm::ivec3 bc =
        glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
    const int block = pyramid_->blockIndex(bc);
    const float h = 0.5f * spacing(lev[0]) - 0.5f;
    const glm::vec3 lo = glm::vec3(bc * kBlockSize) + h,
                    hi = glm::vec3(bc * kBlockSize) + (kBlockSize - 1.0f) - h;
    if (glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi)))
      return trilinearIn(block, bc, lev[0], p);
  }
  T sum{};
  float wsum = 0.0f;
  for (int c = 0; c < 8; ++c) {
    float w = 1.0f;
    glm::vec3 q;
    const float f = spacing(lev[c]);
    for (int a = 0; a < 3; ++a) {
      const int bit = (c >> a) & 1, other = c ^ (1 << a);
      const float lo = bc[c][a] * kBlockSize + 0.5f * f - 0.5f,
                  hi = bc[c][a] * kBlockSize + kBlockSize - 0.5f * f - 0.5f;
      q[a] = std::clamp(p[a], lo, hi);
      if (bc[c][a] == bc[other][a]) { // clamped at the volume edge: one block on this axis
        w *= bit ? 0.0f : 1.0f;
        continue;
      }
      const float fo = spacing(lev[other]);
      // Gap between the lower block's hull end and the upper block's hull start; the pair's two ramps
      // across it sum to 1.
      const float gapLo = bit ? bc[other][a] * kBlockSize + kBlockSize - 0.5f * fo - 0.5f : hi;
      const float gapHi = bit ? lo : bc[other][a] * kBlockSize + 0.5f * fo - 0.5f;
      const float t = std::clamp((p[a] - gapLo) / (gapHi - gapLo), 0.0f, 1.0f);
      w *= bit ? t : 1.0f - t;
    }
    if (w <= 0.0f) continue;
    wsum += w;
    if (lev[c] == kEmptyLevel) {
      sum += w * blockField[idx[c]];
      continue;
    }
    sum += w * trilinearIn(idx[c], bc[c], lev[c], q);
  }
  if (wsum <= 0.0f) { // cannot happen with hulls inside blocks; guards the division
    const glm::ivec3 b =
        glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
    return blockField[pyramid_->blockIndex(b)];
  }
  return sum / wsum;
}

// The blend() above evaluated at every voxel of the CT grid, block octant by block octant: within an
// octant the 8 dual-cell blocks are fixed, so per axis and position their ramp weight, clamped sample index
// and fraction are tabulated once, each block's trilinear samples are computed separably over the box where
// it weighs, and a voxel costs the weight products. Same formula as blend(), so the same values up to float
// rounding. get(i): atlas texel i.
template <typename T, typename Get, typename Put>
void PackedVolume::reconstructWith(const std::vector<T>& blockField, Get get, Put put,
                                   const std::vector<std::uint8_t>* mask,
                                   const std::function<bool(int, int)>* inert) const {
  const glm::ivec3 nb = pyramid_->blockCounts();
  const glm::ivec3 d = pyramid_->geometry().dims;
  constexpr int H = kBlockSize / 2;
  const std::size_t ax = static_cast<std::size_t>(atlas_.x), axy = ax * static_cast<std::size_t>(atlas_.y);
  auto spacing = [](int L) {
    return static_cast<float>(kBlockSize) / samplesPerEdge(L == kEmptyLevel ? kLevels - 1 : L);
  };
  auto texel = [&](int b, const glm::ivec3& s) {
    const glm::ivec3 t = atlasOffset(b) + s;
    return static_cast<std::size_t>(t.z) * axy + static_cast<std::size_t>(t.y) * ax +
           static_cast<std::size_t>(t.x);
  };
  parallelFor(static_cast<long>(pyramid_->blockCount()) * 8, defaultThreadCount(), nullptr, [&](long item) {
    const int block = static_cast<int>(item / 8), o = static_cast<int>(item % 8);
    if (mask && !(*mask)[block]) return;
    const glm::ivec3 oct(o & 1, (o >> 1) & 1, (o >> 2) & 1);
    const glm::ivec3 start = pyramid_->blockCoord(block) * kBlockSize + oct * H;
    if (glm::any(glm::greaterThanEqual(start, d))) return;
    const glm::ivec3 end = glm::min(start + H, d);
    const glm::ivec3 b0 = pyramid_->blockCoord(block) + oct - 1;
    int idx[8], lev[8];
    glm::ivec3 bc[8];
    for (int c = 0; c < 8; ++c) {
      bc[c] = glm::clamp(b0 + glm::ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), glm::ivec3(0), nb - 1);
      idx[c] = pyramid_->blockIndex(bc[c]);
      lev[c] = level(idx[c]);
    }
    if (inert && *inert) {
      int lo = 32767, hi = -32768;
      for (int c = 0; c < 8; ++c)
        lo = std::min<int>(lo, pyramid_->minimum(idx[c])), hi = std::max<int>(hi, pyramid_->maximum(idx[c]));
      if ((*inert)(lo, hi)) {
        for (int z = start.z; z < end.z; ++z)
          for (int y = start.y; y < end.y; ++y)
            for (int x = start.x; x < end.x; ++x) put(x, y, z, static_cast<T>(lo));
        return;
      }
    }
    // A full-resolution block's hull reaches its faces, so in its octant the blend is its own voxels when
    // every other dual-cell block c has zero weight there: it does when, along some axis where c differs
    // from the own block, the block next to c on the own side is at full resolution too (that pair's ramp
    // starts past the own block's face). Octants clamped at the volume faces take the general path.
    const int own = (1 - oct.x) | (1 - oct.y) << 1 | (1 - oct.z) << 2;
    bool copy = lev[own] == 0 && glm::all(glm::greaterThanEqual(b0, glm::ivec3(0))) &&
                glm::all(glm::lessThan(b0 + 1, nb));
    for (int c = 0; c < 8 && copy; ++c) {
      bool zero = c == own;
      for (int a = 0; a < 3 && !zero; ++a) zero = ((c ^ own) >> a & 1) && lev[c ^ (1 << a)] == 0;
      copy = zero;
    }
    if (copy) {
      for (int z = start.z; z < end.z; ++z)
        for (int y = start.y; y < end.y; ++y) {
          const std::size_t row = texel(idx[own], glm::ivec3(start.x, y, z) - bc[own] * kBlockSize);
          for (int x = start.x; x < end.x; ++x)
            put(x, y, z, get(row + static_cast<std::size_t>(x - start.x)));
        }
      return;
    }
    // Per block c and axis: ramp weight, clamped sample index (s0) and fraction at each octant position,
    // and the positions where c weighs (its ramp is separable, so its support is a box).
    const glm::ivec3 size = end - start;
    float w[8][3][H], fr[8][3][H];
    int s0[8][3][H], from[8][3], to[8][3];
    std::size_t base[8];
    bool constant[8], weighs[8]; // constant: one value (an unstored empty block, or a 1^3 level)
    T value[8];
    for (int c = 0; c < 8; ++c) {
      const float f = spacing(lev[c]);
      const int n = lev[c] == kEmptyLevel ? 1 : samplesPerEdge(lev[c]);
      constant[c] = n == 1;
      base[c] = lev[c] == kEmptyLevel ? 0 : texel(idx[c], glm::ivec3(0));
      if (constant[c]) value[c] = lev[c] == kEmptyLevel ? blockField[idx[c]] : get(base[c]);
      weighs[c] = true;
      for (int a = 0; a < 3; ++a) {
        const int bit = (c >> a) & 1, other = c ^ (1 << a);
        const float lo = bc[c][a] * kBlockSize + 0.5f * f - 0.5f,
                    hi = bc[c][a] * kBlockSize + kBlockSize - 0.5f * f - 0.5f;
        const float fo = spacing(lev[other]);
        const float gapLo = bit ? bc[other][a] * kBlockSize + kBlockSize - 0.5f * fo - 0.5f : hi;
        const float gapHi = bit ? lo : bc[other][a] * kBlockSize + 0.5f * fo - 0.5f;
        from[c][a] = H;
        to[c][a] = -1;
        for (int t = 0; t < size[a]; ++t) {
          const float p = static_cast<float>(start[a] + t);
          if (bc[c][a] == bc[other][a])
            w[c][a][t] = bit ? 0.0f : 1.0f;
          else {
            const float r = std::clamp((p - gapLo) / (gapHi - gapLo), 0.0f, 1.0f);
            w[c][a][t] = bit ? r : 1.0f - r;
          }
          if (w[c][a][t] > 0.0f) from[c][a] = std::min(from[c][a], t), to[c][a] = t;
          const float sp = (std::clamp(p, lo, hi) - bc[c][a] * kBlockSize + 0.5f) / f - 0.5f;
          s0[c][a][t] = constant[c] ? 0 : std::clamp(static_cast<int>(std::floor(sp)), 0, n - 2);
          fr[c][a][t] = sp - s0[c][a][t];
        }
        weighs[c] = weighs[c] && to[c][a] >= 0;
      }
    }
    // Per axis, the positions where the own block's ramp is 1 and every block across that axis has 0: in
    // their product only the own block weighs, and the blend is its trilinear value (the same float).
    bool ownOnly[3][H];
    for (int a = 0; a < 3; ++a)
      for (int t = 0; t < size[a]; ++t) {
        ownOnly[a][t] = w[own][a][t] == 1.0f;
        for (int c = 0; c < 8; ++c)
          if ((c ^ own) >> a & 1) ownOnly[a][t] = ownOnly[a][t] && w[c][a][t] == 0.0f;
      }
    // Each weighing block's trilinear samples over its support, separably: along x for the sample rows
    // (y, z) the support reads, then y, then z. The same lerps as one trilinear read per voxel, so the same
    // floats, at a fraction of the reads.
    constexpr int kRows = H + 2; // sample indices an axis' support reads: at most H + 1 distinct
    thread_local std::vector<T> sampled, rowsX, rowsY, sum;
    thread_local std::vector<float> wsum;
    sampled.resize(8 * H * H * H);
    rowsX.resize(kRows * kRows * H);
    rowsY.resize(kRows * H * H);
    auto at = [&](int z, int y, int x) { return (z * H + y) * H + x; };
    for (int c = 0; c < 8; ++c) {
      if (!weighs[c] || constant[c]) continue;
      const int x0 = from[c][0], x1 = to[c][0], y0 = from[c][1], y1 = to[c][1], z0 = from[c][2],
                z1 = to[c][2];
      const int jy0 = s0[c][1][y0], jy1 = s0[c][1][y1] + 1, jz0 = s0[c][2][z0], jz1 = s0[c][2][z1] + 1;
      for (int jz = jz0; jz <= jz1; ++jz)
        for (int jy = jy0; jy <= jy1; ++jy) {
          const std::size_t row =
              base[c] + static_cast<std::size_t>(jz) * axy + static_cast<std::size_t>(jy) * ax;
          T* out = &rowsX[((jz - jz0) * kRows + (jy - jy0)) * H];
          for (int x = x0; x <= x1; ++x) {
            const std::size_t i = row + static_cast<std::size_t>(s0[c][0][x]);
            out[x] = get(i) + fr[c][0][x] * (get(i + 1) - get(i));
          }
        }
      for (int jz = jz0; jz <= jz1; ++jz)
        for (int y = y0; y <= y1; ++y) {
          const T* r0 = &rowsX[((jz - jz0) * kRows + (s0[c][1][y] - jy0)) * H];
          const T* r1 = r0 + H;
          T* out = &rowsY[((jz - jz0) * H + y) * H];
          const float fy = fr[c][1][y];
          for (int x = x0; x <= x1; ++x) out[x] = r0[x] + fy * (r1[x] - r0[x]);
        }
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y) {
          const T* r0 = &rowsY[((s0[c][2][z] - jz0) * H + y) * H];
          const T* r1 = r0 + H * H;
          T* out = &sampled[c * H * H * H + at(z, y, 0)];
          const float fz = fr[c][2][z];
          for (int x = x0; x <= x1; ++x) out[x] = r0[x] + fz * (r1[x] - r0[x]);
        }
    }
    auto sample = [&](int c, int i) { return constant[c] ? value[c] : sampled[c * H * H * H + i]; };
    // The normalised blend, block by block in the order of blend() (zero weights add nothing).
    sum.assign(H * H * H, T{});
    wsum.assign(H * H * H, 0.0f);
    for (int c = 0; c < 8; ++c) {
      if (!weighs[c]) continue;
      for (int z = from[c][2]; z <= to[c][2]; ++z)
        for (int y = from[c][1]; y <= to[c][1]; ++y) {
          for (int x = from[c][0]; x <= to[c][0]; ++x) {
            const float wc = w[c][0][x] * w[c][1][y] * w[c][2][z];
            if (wc <= 0.0f) continue;
            const int i = at(z, y, x);
            wsum[i] += wc;
            sum[i] += wc * sample(c, i);
          }
        }
    }
    for (int z = 0; z < size.z; ++z)
      for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
          const int i = at(z, y, x);
          if (ownOnly[0][x] && ownOnly[1][y] && ownOnly[2][z])
            put(start.x + x, start.y + y, start.z + z, sample(own, i));
          else
            put(start.x + x, start.y + y, start.z + z, wsum[i] > 0.0f ? sum[i] / wsum[i] : blockField[block]);
        }
  });
}

Volume PackedVolume::reconstruct() const {
  Volume out(pyramid_->geometry());
  reconstructWith<float>(
      blockValueF_, [&](std::size_t i) { return static_cast<float>(data_[i]); },
      [&](int x, int y, int z, float v) { out.at(x, y, z) = roundToInt16(v); });
  return out;
}

void PackedVolume::reconstructBlocks(const std::vector<std::uint8_t>& mask, std::int16_t* origin,
                                     std::size_t rowStride, std::size_t planeStride,
                                     const std::function<bool(int, int)>& inert) const {
  if (static_cast<int>(mask.size()) != pyramid_->blockCount())
    throw Error(
        cat("reconstructBlocks: mask of ", mask.size(), " blocks, expected ", pyramid_->blockCount()));
  reconstructWith<float>(
      blockValueF_, [&](std::size_t i) { return static_cast<float>(data_[i]); },
      [&](int x, int y, int z, float v) {
        origin[static_cast<std::size_t>(x) + y * rowStride + z * planeStride] = roundToInt16(v);
      },
      &mask, &inert);
}

LightVolume PackedVolume::reconstructField(const std::vector<glm::vec3>& field,
                                           const std::vector<glm::vec3>& blockField) const {
  LightVolume out(pyramid_->geometry());
  reconstructWith<glm::vec3>(
      blockField, [&](std::size_t i) { return field[i]; },
      [&](int x, int y, int z, const glm::vec3& v) { out.at(x, y, z) = v; });
  return out;
}

void PackedVolume::reconstructField(const std::vector<glm::vec3>& field,
                                    const std::vector<glm::vec3>& blockField,
                                    const std::vector<std::uint8_t>& mask, LightVolume* out) const {
  if (static_cast<int>(mask.size()) != pyramid_->blockCount() ||
      !out->geometry.sameGrid(pyramid_->geometry()) || out->voxels.size() != out->geometry.voxelCount())
    throw Error("reconstructField: mask or output does not match the packed volume's grid");
  reconstructWith<glm::vec3>(
      blockField, [&](std::size_t i) { return field[i]; },
      [&](int x, int y, int z, const glm::vec3& v) { out->at(x, y, z) = v; }, &mask);
}

float PackedVolume::sample(const glm::vec3& p) const {
  return blend<float>(p, blockValueF_, [&](int b, const glm::ivec3& s) {
    const glm::ivec3 t = atlasOffset(b) + s;
    return static_cast<float>(data_[(static_cast<std::size_t>(t.z) * atlas_.y + t.y) * atlas_.x + t.x]);
  });
}

template <typename T>
T PackedVolume::sampleField(const std::vector<T>& field, const std::vector<T>& blockField,
                            const glm::vec3& p) const {
  return blend<T>(p, blockField, [&](int b, const glm::ivec3& s) {
    const glm::ivec3 t = atlasOffset(b) + s;
    return field[(static_cast<std::size_t>(t.z) * atlas_.y + t.y) * atlas_.x + t.x];
  });
}

template float PackedVolume::sampleField<float>(const std::vector<float>&, const std::vector<float>&,
                                                const glm::vec3&) const;
template glm::vec3 PackedVolume::sampleField<glm::vec3>(const std::vector<glm::vec3>&,
                                                        const std::vector<glm::vec3>&,
                                                        const glm::vec3&) const;

} // namespace lao
