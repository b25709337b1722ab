#include "LAOCore/PackedVolume.h"

#include "LAOCore/Parallel.h"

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
constexpr int kHalf = kBlockSize / 2; // edge of a block octant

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

// The stored blocks (all but kEmptyLevel), validated, largest first: a running cell counter then stays
// aligned to every block's size (buddy allocation).
std::vector<int> packingOrder(const std::vector<std::uint8_t>& levels) {
  std::vector<int> order;
  for (int b = 0; b < static_cast<int>(levels.size()); ++b) {
    if (levels[b] == kEmptyLevel) continue;
    const bool flagged = (levels[b] & kEmptyFlag) != 0;
    if ((!flagged && levels[b] > kCoarsestNonEmpty) || (flagged && storageLevel(levels[b]) >= kLevels))
      throw Error(cat("packing: block ", b, " has level ", int(levels[b]), ", expected 0 to ",
                      kCoarsestNonEmpty, ", ", kEmptyFlag, " + 0 to ", kLevels - 1, " (empty, stored) or ",
                      kEmptyLevel, " (empty)"));
    order.push_back(b);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return storageLevel(levels[a]) < storageLevel(levels[b]); });
  return order;
}

// A grid of 16^3 slots holding `cells` 4^3 cells, as near a cube as the slot count allows with at most
// maxXY slots along x and y.
glm::ivec3 slotGrid(long cells, int maxXY) {
  const long slots = std::max(1L, (cells + kSlotCells - 1) / kSlotCells);
  glm::ivec3 grid;
  grid.x = std::min(maxXY, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(slots)) - 1e-9)));
  grid.y =
      std::min(maxXY, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(slots) / grid.x) - 1e-9)));
  grid.z = static_cast<int>((slots + static_cast<long>(grid.x) * grid.y - 1) /
                            (static_cast<long>(grid.x) * grid.y));
  return grid;
}

// Per block: 1 when it and its neighbours (26, or fewer at the volume edge) are stored at the same level.
std::vector<std::uint8_t> uniformNeighbourhoods(const BlockPyramid& pyramid,
                                                const std::vector<std::uint8_t>& levels) {
  const glm::ivec3 nbc = pyramid.blockCounts();
  std::vector<std::uint8_t> uniform(pyramid.blockCount(), 0);
  for (int b = 0; b < pyramid.blockCount(); ++b) {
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
    uniform[b] = same;
  }
  return uniform;
}
} // namespace

PackedVolume::PackedVolume(const BlockPyramid& pyramid, const std::vector<std::uint8_t>& levels, int maxSide)
    : pyramid_(&pyramid) {
  if (maxSide != 0 && maxSide < kBlockSize)
    throw Error(cat("packing: an atlas side of at most ", maxSide, " texels holds no 16^3 slot"));
  const int nb = pyramid.blockCount();
  if (static_cast<int>(levels.size()) != nb)
    throw Error(cat("packing: ", levels.size(), " block levels for ", nb, " blocks"));
  const std::vector<int> order = packingOrder(levels);
  std::vector<int> firstCell(nb, -1);
  long cells = 0;
  for (int b : order) {
    firstCell[b] = static_cast<int>(cells);
    const int n = std::max(1, samplesPerEdge(storageLevel(levels[b])) / kCellSize); // 2^3, 1^3: a whole cell
    cells += n * n * n;
  }
  const glm::ivec3 grid = slotGrid(cells, maxSide > 0 ? maxSide / kBlockSize : 65535 / kBlockSize);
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
  uniform_ = uniformNeighbourhoods(pyramid, levels);
  // Level-0 blocks are copied in block order, a block row at a time (a streamed pyramid reads them so).
  std::vector<glm::ivec3> origins(nb);
  std::vector<std::uint8_t> full(nb, 0);
  for (int b : order) {
    const int slot = firstCell[b] / kSlotCells;
    const glm::ivec3 slotOrigin =
        glm::ivec3(slot % grid.x, (slot / grid.x) % grid.y, slot / (grid.x * grid.y)) * kBlockSize;
    origins[b] = slotOrigin + mortonCell(firstCell[b] % kSlotCells) * kCellSize;
    if (storageLevel(levels[b]) == 0) {
      full[b] = 1;
      continue;
    }
    std::int16_t src[kBlockSize * kBlockSize * kBlockSize];
    pyramid.copyLevel(b, storageLevel(levels[b]), src);
    place(b, levels[b], origins[b], src);
  }
  pyramid.forEachFullBlock(full,
                           [&](int b, const std::int16_t* src) { place(b, levels[b], origins[b], src); });
}

// Block b's samples at its level (src) into the atlas at `origin`, with its forward-index texel and the
// reverse-index texels of its cells.
void PackedVolume::place(int b, int levelValue, const glm::ivec3& origin, const std::int16_t* src) {
  const int L = storageLevel(levelValue), n = samplesPerEdge(L);
  const glm::ivec3 cg = cellCount();
  forward_[b] = {static_cast<std::uint16_t>(origin.x), static_cast<std::uint16_t>(origin.y),
                 static_cast<std::uint16_t>(origin.z), static_cast<std::uint16_t>(levelValue)};
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      std::copy_n(
          src + (z * n + y) * n, n,
          data_.begin() +
              ((static_cast<std::size_t>(origin.z + z) * atlas_.y + origin.y + y) * atlas_.x + origin.x));
  const glm::ivec3 bc = pyramid_->blockCoord(b);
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

namespace {
// The 8 blocks whose centres surround a dual cell, b0 the lowest, clamped to the volume's blocks.
struct DualCell {
  int idx[8], lev[8];
  glm::ivec3 bc[8];
};
DualCell dualCell(const PackedVolume& pv, const glm::ivec3& b0) {
  const BlockPyramid& py = pv.pyramid();
  const glm::ivec3 nb = py.blockCounts();
  DualCell d;
  for (int c = 0; c < 8; ++c) {
    d.bc[c] = glm::clamp(b0 + glm::ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), glm::ivec3(0), nb - 1);
    d.idx[c] = py.blockIndex(d.bc[c]);
    d.lev[c] = pv.level(d.idx[c]);
  }
  return d;
}

// Whether p lies inside the sample hull of block bc at level L.
bool insideHull(const glm::vec3& p, const glm::ivec3& bc, int L) {
  const float h = 0.5f * sampleSpacing(L) - 0.5f;
  const glm::vec3 lo = glm::vec3(bc * kBlockSize) + h,
                  hi = glm::vec3(bc * kBlockSize) + (kBlockSize - 1.0f) - h;
  return glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi));
}

// Dual-cell block c's weight at p (per axis: 1 inside its hull, a linear ramp across the gap to the
// neighbour's hull; the pair's two ramps sum to 1), and p clamped into c's hull (*q).
float dualCellWeight(const DualCell& d, int c, const glm::vec3& p, glm::vec3* q) {
  float w = 1.0f;
  const float f = sampleSpacing(d.lev[c]);
  for (int a = 0; a < 3; ++a) {
    const int bit = (c >> a) & 1, other = c ^ (1 << a);
    const float lo = d.bc[c][a] * kBlockSize + 0.5f * f - 0.5f,
                hi = d.bc[c][a] * kBlockSize + kBlockSize - 0.5f * f - 0.5f;
    (*q)[a] = std::clamp(p[a], lo, hi);
    if (d.bc[c][a] == d.bc[other][a]) { // clamped at the volume edge: one block on this axis
      w *= bit ? 0.0f : 1.0f;
      continue;
    }
    const float fo = sampleSpacing(d.lev[other]);
    // Gap between the lower block's hull end and the upper block's hull start.
    const float gapLo = bit ? d.bc[other][a] * kBlockSize + kBlockSize - 0.5f * fo - 0.5f : hi;
    const float gapHi = bit ? lo : d.bc[other][a] * kBlockSize + 0.5f * fo - 0.5f;
    const float t = std::clamp((p[a] - gapLo) / (gapHi - gapLo), 0.0f, 1.0f);
    w *= bit ? t : 1.0f - t;
  }
  return w;
}
} // namespace

// Trilinear interpolation of block `block` (coordinates bc, level L) at q, clamped into its samples.
template <typename T, typename Get>
T PackedVolume::trilinearIn(int block, const glm::ivec3& bc, int L, const glm::vec3& q, Get get) const {
  const int n = samplesPerEdge(L);
  if (n == 1) return get(block, glm::ivec3(0));
  const float f = sampleSpacing(L);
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
  const glm::ivec3 own =
      glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
  const int ownBlock = pyramid_->blockIndex(own);
  // Fast path: a block whose 26 neighbours share its level is, inside its hull, its own trilinear field.
  if (uniform_[ownBlock] && insideHull(p, own, level(ownBlock)))
    return trilinearIn<T>(ownBlock, own, level(ownBlock), p, get);
  const DualCell cell = dualCell(*this, glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize) - 0.5f)));
  const int* lev = cell.lev;
  // Fast path: with all 8 blocks at one level, inside a block's hull the blend is that block's trilinear.
  if (lev[0] != kEmptyLevel && std::all_of(lev + 1, lev + 8, [&](int l) { return l == lev[0]; }) &&
      insideHull(p, own, lev[0]))
    return trilinearIn<T>(ownBlock, own, lev[0], p, get);
  T sum{};
  float wsum = 0.0f;
  for (int c = 0; c < 8; ++c) {
    glm::vec3 q;
    const float w = dualCellWeight(cell, c, p, &q);
    if (w <= 0.0f) continue;
    wsum += w;
    if (lev[c] == kEmptyLevel) {
      sum += w * blockField[cell.idx[c]];
      continue;
    }
    sum += w * trilinearIn<T>(cell.idx[c], cell.bc[c], lev[c], q, get);
  }
  if (wsum <= 0.0f)
    return blockField[ownBlock]; // cannot happen with hulls inside blocks; guards the division
  return sum / wsum;
}

namespace {
// Atlas index of sample s of stored block b.
std::size_t atlasIndex(const PackedVolume& pv, int b, const glm::ivec3& s) {
  const glm::ivec3 t = pv.atlasOffset(b) + s;
  const std::size_t ax = static_cast<std::size_t>(pv.atlasSize().x), axy = ax * pv.atlasSize().y;
  return static_cast<std::size_t>(t.z) * axy + static_cast<std::size_t>(t.y) * ax +
         static_cast<std::size_t>(t.x);
}

// One block octant of the CT grid: voxels [start, start + size), whose dual cell is fixed.
struct Octant {
  int own;          // the corner of its block in the dual cell
  glm::ivec3 start; // first voxel
  glm::ivec3 size;  // voxels per axis (fewer than kHalf at the volume's far faces)
  glm::ivec3 b0;    // the dual cell's lowest block (unclamped)
  DualCell cell;
};

// A full-resolution block's hull reaches its faces, so in its octant the blend is its own voxels when every
// other dual-cell block c has zero weight there: it does when, along some axis where c differs from the own
// block, the block next to c on the own side is at full resolution too (that pair's ramp starts past the own
// block's face). Octants clamped at the volume faces take the general path.
bool ownVoxelsOnly(const Octant& o, const glm::ivec3& nb) {
  const int* lev = o.cell.lev;
  bool copy = lev[o.own] == 0 && glm::all(glm::greaterThanEqual(o.b0, glm::ivec3(0))) &&
              glm::all(glm::lessThan(o.b0 + 1, nb));
  for (int c = 0; c < 8 && copy; ++c) {
    bool zero = c == o.own;
    for (int a = 0; a < 3 && !zero; ++a) zero = ((c ^ o.own) >> a & 1) && lev[c ^ (1 << a)] == 0;
    copy = zero;
  }
  return copy;
}

// Per dual-cell block c and axis a, at the octant's positions t (voxel start[a] + t): c's ramp weight w, its
// clamped sample index s0 and fraction fr, and [from, to], the positions where w > 0 (the ramp is
// separable, so c weighs in a box). constant: c holds one value (an unstored empty block, or a 1^3 level);
// base: its first atlas texel. ownOnly[a][t]: the own block's ramp is 1 and every block across axis a has 0.
template <typename T> struct OctantRamps {
  float w[8][3][kHalf], fr[8][3][kHalf];
  int s0[8][3][kHalf], from[8][3], to[8][3];
  std::size_t base[8];
  bool constant[8], weighs[8];
  T value[8];
  bool ownOnly[3][kHalf];
};

// The octant's ramp tables (the per-axis factors of dualCellWeight, and trilinearIn's sample positions).
template <typename T, typename Get>
void octantRamps(const PackedVolume& pv, const Octant& o, const std::vector<T>& blockField, Get get,
                 OctantRamps<T>& r) {
  const DualCell& d = o.cell;
  for (int c = 0; c < 8; ++c) {
    const float f = sampleSpacing(d.lev[c]);
    const int n = d.lev[c] == kEmptyLevel ? 1 : samplesPerEdge(d.lev[c]);
    r.constant[c] = n == 1;
    r.base[c] = d.lev[c] == kEmptyLevel ? 0 : atlasIndex(pv, d.idx[c], glm::ivec3(0));
    if (r.constant[c]) r.value[c] = d.lev[c] == kEmptyLevel ? blockField[d.idx[c]] : get(r.base[c]);
    r.weighs[c] = true;
    for (int a = 0; a < 3; ++a) {
      const int bit = (c >> a) & 1, other = c ^ (1 << a);
      const float lo = d.bc[c][a] * kBlockSize + 0.5f * f - 0.5f,
                  hi = d.bc[c][a] * kBlockSize + kBlockSize - 0.5f * f - 0.5f;
      const float fo = sampleSpacing(d.lev[other]);
      const float gapLo = bit ? d.bc[other][a] * kBlockSize + kBlockSize - 0.5f * fo - 0.5f : hi;
      const float gapHi = bit ? lo : d.bc[other][a] * kBlockSize + 0.5f * fo - 0.5f;
      r.from[c][a] = kHalf;
      r.to[c][a] = -1;
      for (int t = 0; t < o.size[a]; ++t) {
        const float p = static_cast<float>(o.start[a] + t);
        if (d.bc[c][a] == d.bc[other][a])
          r.w[c][a][t] = bit ? 0.0f : 1.0f;
        else {
          const float ramp = std::clamp((p - gapLo) / (gapHi - gapLo), 0.0f, 1.0f);
          r.w[c][a][t] = bit ? ramp : 1.0f - ramp;
        }
        if (r.w[c][a][t] > 0.0f) r.from[c][a] = std::min(r.from[c][a], t), r.to[c][a] = t;
        const float sp = (std::clamp(p, lo, hi) - d.bc[c][a] * kBlockSize + 0.5f) / f - 0.5f;
        r.s0[c][a][t] = r.constant[c] ? 0 : std::clamp(static_cast<int>(std::floor(sp)), 0, n - 2);
        r.fr[c][a][t] = sp - r.s0[c][a][t];
      }
      r.weighs[c] = r.weighs[c] && r.to[c][a] >= 0;
    }
  }
  // In a product of ownOnly positions only the own block weighs: the blend is its trilinear (the same float).
  for (int a = 0; a < 3; ++a)
    for (int t = 0; t < o.size[a]; ++t) {
      r.ownOnly[a][t] = r.w[o.own][a][t] == 1.0f;
      for (int c = 0; c < 8; ++c)
        if ((c ^ o.own) >> a & 1) r.ownOnly[a][t] = r.ownOnly[a][t] && r.w[c][a][t] == 0.0f;
    }
}

constexpr int at(int z, int y, int x) { // octant voxel (x, y, z) in the per-octant arrays
  return (z * kHalf + y) * kHalf + x;
}

// Each weighing block's trilinear samples over its support, separably: along x for the sample rows (y, z)
// the support reads, then y, then z, into sampled[c * kHalf^3 + at(z, y, x)]. The same lerps as one
// trilinear read per voxel, so the same floats, at a fraction of the reads.
template <typename T, typename Get>
void separableSamples(const PackedVolume& pv, const OctantRamps<T>& r, Get get, std::vector<T>& sampled) {
  constexpr int H = kHalf, kRows = H + 2; // sample indices an axis' support reads: at most H + 1 distinct
  const std::size_t ax = static_cast<std::size_t>(pv.atlasSize().x), axy = ax * pv.atlasSize().y;
  thread_local std::vector<T> rowsX, rowsY;
  sampled.resize(8 * H * H * H);
  rowsX.resize(kRows * kRows * H);
  rowsY.resize(kRows * H * H);
  for (int c = 0; c < 8; ++c) {
    if (!r.weighs[c] || r.constant[c]) continue;
    const int x0 = r.from[c][0], x1 = r.to[c][0], y0 = r.from[c][1], y1 = r.to[c][1], z0 = r.from[c][2],
              z1 = r.to[c][2];
    const int jy0 = r.s0[c][1][y0], jy1 = r.s0[c][1][y1] + 1, jz0 = r.s0[c][2][z0], jz1 = r.s0[c][2][z1] + 1;
    for (int jz = jz0; jz <= jz1; ++jz)
      for (int jy = jy0; jy <= jy1; ++jy) {
        const std::size_t row =
            r.base[c] + static_cast<std::size_t>(jz) * axy + static_cast<std::size_t>(jy) * ax;
        T* out = &rowsX[((jz - jz0) * kRows + (jy - jy0)) * H];
        for (int x = x0; x <= x1; ++x) {
          const std::size_t i = row + static_cast<std::size_t>(r.s0[c][0][x]);
          out[x] = get(i) + r.fr[c][0][x] * (get(i + 1) - get(i));
        }
      }
    for (int jz = jz0; jz <= jz1; ++jz)
      for (int y = y0; y <= y1; ++y) {
        const T* r0 = &rowsX[((jz - jz0) * kRows + (r.s0[c][1][y] - jy0)) * H];
        const T* r1 = r0 + H;
        T* out = &rowsY[((jz - jz0) * H + y) * H];
        const float fy = r.fr[c][1][y];
        for (int x = x0; x <= x1; ++x) out[x] = r0[x] + fy * (r1[x] - r0[x]);
      }
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        const T* r0 = &rowsY[((r.s0[c][2][z] - jz0) * H + y) * H];
        const T* r1 = r0 + H * H;
        T* out = &sampled[c * H * H * H + at(z, y, 0)];
        const float fz = r.fr[c][2][z];
        for (int x = x0; x <= x1; ++x) out[x] = r0[x] + fz * (r1[x] - r0[x]);
      }
  }
}

// The normalised blend at the octant's voxels, block by block in the order of blend() (zero weights add
// nothing), handed to put; where only the own block weighs, its trilinear value itself.
template <typename T, typename Put>
void putBlend(const Octant& o, const OctantRamps<T>& r, const std::vector<T>& sampled, const T& fallback,
              Put put) {
  constexpr int H = kHalf;
  auto sample = [&](int c, int i) { return r.constant[c] ? r.value[c] : sampled[c * H * H * H + i]; };
  thread_local std::vector<T> sum;
  thread_local std::vector<float> wsum;
  sum.assign(H * H * H, T{});
  wsum.assign(H * H * H, 0.0f);
  for (int c = 0; c < 8; ++c) {
    if (!r.weighs[c]) continue;
    for (int z = r.from[c][2]; z <= r.to[c][2]; ++z)
      for (int y = r.from[c][1]; y <= r.to[c][1]; ++y)
        for (int x = r.from[c][0]; x <= r.to[c][0]; ++x) {
          const float wc = r.w[c][0][x] * r.w[c][1][y] * r.w[c][2][z];
          if (wc <= 0.0f) continue;
          const int i = at(z, y, x);
          wsum[i] += wc;
          sum[i] += wc * sample(c, i);
        }
  }
  for (int z = 0; z < o.size.z; ++z)
    for (int y = 0; y < o.size.y; ++y)
      for (int x = 0; x < o.size.x; ++x) {
        const int i = at(z, y, x);
        if (r.ownOnly[0][x] && r.ownOnly[1][y] && r.ownOnly[2][z])
          put(o.start.x + x, o.start.y + y, o.start.z + z, sample(o.own, i));
        else
          put(o.start.x + x, o.start.y + y, o.start.z + z, wsum[i] > 0.0f ? sum[i] / wsum[i] : fallback);
      }
}
// An octant whose 8 dual-cell blocks' [min, max] union only holds values inert() cannot tell apart: filled
// with the union's lo (true), else untouched (false).
template <typename T, typename Put>
bool fillInert(const BlockPyramid& py, const Octant& o, const std::function<bool(int, int)>& inert, Put put) {
  int lo = 32767, hi = -32768;
  for (int c = 0; c < 8; ++c)
    lo = std::min<int>(lo, py.minimum(o.cell.idx[c])), hi = std::max<int>(hi, py.maximum(o.cell.idx[c]));
  if (!inert(lo, hi)) return false;
  for (int z = o.start.z; z < o.start.z + o.size.z; ++z)
    for (int y = o.start.y; y < o.start.y + o.size.y; ++y)
      for (int x = o.start.x; x < o.start.x + o.size.x; ++x) put(x, y, z, static_cast<T>(lo));
  return true;
}
} // namespace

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
  parallelFor(static_cast<long>(pyramid_->blockCount()) * 8, defaultThreadCount(), nullptr, [&](long item) {
    const int block = static_cast<int>(item / 8), oi = static_cast<int>(item % 8);
    if (mask && !(*mask)[block]) return;
    const glm::ivec3 oct(oi & 1, (oi >> 1) & 1, (oi >> 2) & 1);
    Octant o;
    o.own = (1 - oct.x) | (1 - oct.y) << 1 | (1 - oct.z) << 2;
    o.start = pyramid_->blockCoord(block) * kBlockSize + oct * kHalf;
    if (glm::any(glm::greaterThanEqual(o.start, d))) return;
    o.size = glm::min(o.start + kHalf, d) - o.start;
    o.b0 = pyramid_->blockCoord(block) + oct - 1;
    o.cell = dualCell(*this, o.b0);
    if (inert && *inert && fillInert<T>(*pyramid_, o, *inert, put)) return;
    if (ownVoxelsOnly(o, nb)) { // copy the own block's voxels
      for (int z = o.start.z; z < o.start.z + o.size.z; ++z)
        for (int y = o.start.y; y < o.start.y + o.size.y; ++y) {
          const std::size_t row = atlasIndex(*this, o.cell.idx[o.own],
                                             glm::ivec3(o.start.x, y, z) - o.cell.bc[o.own] * kBlockSize);
          for (int x = o.start.x; x < o.start.x + o.size.x; ++x)
            put(x, y, z, get(row + static_cast<std::size_t>(x - o.start.x)));
        }
      return;
    }
    OctantRamps<T> ramps;
    thread_local std::vector<T> sampled;
    octantRamps(*this, o, blockField, get, ramps);
    separableSamples(*this, ramps, get, sampled);
    putBlend(o, ramps, sampled, blockField[block], put);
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

void PackedVolume::reconstructBlocks(const std::vector<std::uint8_t>& mask,
                                     BrickCache<std::int16_t>* out) const {
  if (static_cast<int>(mask.size()) != pyramid_->blockCount())
    throw Error(
        cat("reconstructBlocks: mask of ", mask.size(), " blocks, expected ", pyramid_->blockCount()));
  reconstructWith<float>(
      blockValueF_, [&](std::size_t i) { return static_cast<float>(data_[i]); },
      [&](int x, int y, int z, float v) { out->put(x, y, z, roundToInt16(v)); }, &mask);
}

void PackedVolume::reconstructField(const std::vector<glm::vec3>& field,
                                    const std::vector<glm::vec3>& blockField,
                                    const std::vector<std::uint8_t>& mask, BrickCache<glm::vec3>* out) const {
  if (static_cast<int>(mask.size()) != pyramid_->blockCount())
    throw Error(cat("reconstructField: mask of ", mask.size(), " blocks, expected ", pyramid_->blockCount()));
  reconstructWith<glm::vec3>(
      blockField, [&](std::size_t i) { return field[i]; },
      [&](int x, int y, int z, const glm::vec3& v) { out->put(x, y, z, v); }, &mask);
}

void PackedVolume::reconstructFieldSlices(const std::vector<glm::vec3>& field,
                                          const std::vector<glm::vec3>& blockField, int z0, int z1,
                                          glm::vec3* out) const {
  const glm::ivec3 d = pyramid_->geometry().dims;
  if (z0 < 0 || z1 > d.z || z0 >= z1)
    throw Error(cat("reconstructFieldSlices: slices [", z0, ", ", z1, ") of a grid of ", d.z));
  std::vector<std::uint8_t> mask(pyramid_->blockCount(), 0); // the blocks the slices cut
  for (int b = 0; b < pyramid_->blockCount(); ++b) {
    const int bz = pyramid_->blockCoord(b).z * kBlockSize;
    mask[b] = bz < z1 && bz + kBlockSize > z0;
  }
  const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
  reconstructWith<glm::vec3>(
      blockField, [&](std::size_t i) { return field[i]; },
      [&](int x, int y, int z, const glm::vec3& v) {
        if (z >= z0 && z < z1) out[(z - z0) * plane + static_cast<std::size_t>(y) * d.x + x] = v;
      },
      &mask);
}

std::size_t PackedVolume::bytes() const {
  return data_.size() * sizeof(data_[0]) + forward_.size() * sizeof(forward_[0]) +
         blockValue_.size() * sizeof(blockValue_[0]) + blockValueF_.size() * sizeof(float) + uniform_.size() +
         reverse_.size() * sizeof(reverse_[0]);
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
