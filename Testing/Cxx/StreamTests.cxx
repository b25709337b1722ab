// Volumes read slab by slab (openVolumeSource, the streamed BlockPyramid): the same slices, pyramid and
// packed volume as the whole volume read into memory, for raw NRRD (attached and detached, either byte
// order), gzip NRRD and MetaImage (raw and compressed); files that cannot stream say why.
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/Phantom.h"
#include "LAOIO/VolumeIO.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace lao;
using test::TempDir;

namespace {
// Sides that are not multiples of a block, so the padded edge blocks are read from the slabs too.
Volume phantom() {
  return makeHeadPhantom(glm::ivec3(37, 41, 35));
}

void writeSlabs(const Volume& v, const std::string& path) {
  const std::size_t plane = static_cast<std::size_t>(v.dims().x) * v.dims().y;
  writeVolumeSlabs(
      v.geometry, 4,
      [&](int z0, int z1, std::int16_t* out) {
        std::copy(v.voxels.begin() + plane * z0, v.voxels.begin() + plane * z1, out);
      },
      path);
}

// A detached big-endian header (.nhdr) with its raw data beside it.
std::string writeBigEndianNhdr(const Volume& v, const TempDir& dir) {
  std::ofstream data(dir / "data.raw", std::ios::binary);
  for (std::int16_t h : v.voxels) {
    const auto u = static_cast<std::uint16_t>(h);
    const char b[2] = {static_cast<char>(u >> 8), static_cast<char>(u & 255)};
    data.write(b, 2);
  }
  const glm::dvec3 s = v.geometry.spacing, o = v.geometry.origin;
  return dir.write("vol.nhdr", cat("NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\n",
                                   "sizes: ", v.dims().x, " ", v.dims().y, " ", v.dims().z,
                                   "\nspace directions: (", s.x, ",0,0) (0,", s.y, ",0) (0,0,", s.z,
                                   ")\nkinds: domain domain domain\nendian: big\nencoding: raw\n",
                                   "space origin: (", o.x, ",", o.y, ",", o.z, ")\ndata file: data.raw\n\n"));
}

void expectSamePyramid(const BlockPyramid& a, const BlockPyramid& b) {
  ASSERT_EQ(a.blockCount(), b.blockCount());
  for (int k = 0; k < a.blockCount(); ++k) {
    ASSERT_EQ(a.minimum(k), b.minimum(k)) << "block " << k;
    ASSERT_EQ(a.maximum(k), b.maximum(k)) << "block " << k;
    ASSERT_EQ(a.voxelCount(k), b.voxelCount(k)) << "block " << k;
    for (int l = 0; l < multires::kLevels; ++l) {
      std::int16_t x[4096], y[4096];
      a.copyLevel(k, l, x);
      b.copyLevel(k, l, y);
      const int n = multires::samplesPerEdge(l);
      ASSERT_TRUE(std::equal(x, x + n * n * n, y)) << "block " << k << " level " << l;
      if (l > 0) {
        const std::uint16_t *ja = a.jointHistogram(k, l), *jb = b.jointHistogram(k, l);
        const int bins = multires::kHistogramBins * multires::kHistogramBins;
        ASSERT_TRUE(std::equal(ja, ja + bins, jb)) << "block " << k << " level " << l;
      }
    }
  }
}
} // namespace

TEST(StreamedVolume, SlicesPyramidAndPackingEqualTheWholeVolume) {
  TempDir dir;
  const Volume v = phantom();
  writeSlabs(v, dir / "vol.nrrd");
  writeSlabs(v, dir / "vol.mha");
  const std::string nhdr = writeBigEndianNhdr(v, dir);
  writeVolume(v, dir / "gz.nrrd"); // ITK's NRRD writer compresses: inflated once into a temporary
  writeVolume(v, dir / "z.mha");   // and its MetaImage writer (a zlib stream): the same
  {
    std::ifstream z(dir / "z.mha");
    std::string header(400, '\0');
    z.read(&header[0], 400);
    ASSERT_NE(header.find("CompressedData = True"), std::string::npos) << "the .mha is really compressed";
  }
  const BlockPyramid whole(v);
  // Levels 0-2, empty stored and empty, mixed over the blocks, as an LOD selection leaves them.
  const std::uint8_t choices[] = {0, 1, 2, multires::kEmptyFlag | 1, multires::kEmptyLevel, 0};
  std::vector<std::uint8_t> levels(static_cast<std::size_t>(whole.blockCount()));
  for (std::size_t b = 0; b < levels.size(); ++b) levels[b] = choices[b % 6];
  const PackedVolume packedWhole(whole, levels);
  for (const std::string& path : {dir / "vol.nrrd", dir / "vol.mha", nhdr, dir / "gz.nrrd", dir / "z.mha"}) {
    std::string why;
    const auto source = openVolumeSource(path, &why);
    ASSERT_TRUE(source) << path << ": " << why;
    EXPECT_TRUE(source->geometry().sameGrid(v.geometry, 1e-4)) << path; // the .nhdr: 6 digits
    std::vector<std::int16_t> slices(v.voxels.size());
    source->readSlices(0, v.dims().z, slices.data());
    EXPECT_EQ(slices, v.voxels) << path;
    const BlockPyramid streamed(source);
    EXPECT_TRUE(streamed.streamed());
    expectSamePyramid(whole, streamed);
    const PackedVolume packed(streamed, levels);
    EXPECT_EQ(packed.atlas(), packedWhole.atlas()) << path;
    EXPECT_EQ(packed.forwardIndex(), packedWhole.forwardIndex()) << path;
    EXPECT_EQ(packed.reverseIndex(), packedWhole.reverseIndex()) << path;
  }
}

// The pyramid of a streamed volume counts its bytes as it reads (they depend on the data: uniform blocks
// share theirs) and stops in one line past its limit, having held no more than that.
TEST(StreamedVolume, APyramidOverItsLimitStopsInOneLine) {
  Geometry g;
  g.dims = {64, 64, 64};
  Volume noise(g);
  std::uint32_t x = 12345;
  for (std::int16_t& h : noise.voxels) h = static_cast<std::int16_t>((x = x * 1664525u + 1013904223u) >> 22);
  const auto source = std::make_shared<VolumeInMemory>(noise);
  const std::size_t need = BlockPyramid(source).bytes();
  EXPECT_GT(need, noise.voxels.size() / 2) << "noise: no block is uniform, each keeps its samples";
  EXPECT_NO_THROW(BlockPyramid(source, need + 64 * 64 * 16 * 2)); // its bytes and one slab
  try {
    BlockPyramid(source, need / 2);
    ADD_FAILURE() << "a pyramid over its limit was built";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("a volume in memory: its block pyramid needs more than the "), std::string::npos) << m;
    EXPECT_NE(m.find(" of 4 block rows)"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(StreamedVolume, FilesThatCannotStreamSayWhy) {
  TempDir dir;
  const Volume v = phantom();
  writeVolume(v, dir / "v.nii");
  std::string why;
  EXPECT_FALSE(openVolumeSource(dir / "v.nii", &why));
  EXPECT_NE(why.find("raw NRRD and MetaImage"), std::string::npos) << why;
  // A raw file whose data was cut short is an error naming the bytes, not a stream that reads garbage.
  writeSlabs(v, dir / "cut.nrrd");
  std::filesystem::resize_file(dir / "cut.nrrd", std::filesystem::file_size(dir / "cut.nrrd") - 100);
  try {
    openVolumeSource(dir / "cut.nrrd", &why);
    ADD_FAILURE() << "a cut file opened";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the data ends after"), std::string::npos) << e.what();
  }
  // A gzip stream cut short: the same, from the inflation.
  writeVolume(v, dir / "gzcut.nrrd");
  std::filesystem::resize_file(dir / "gzcut.nrrd", std::filesystem::file_size(dir / "gzcut.nrrd") - 100);
  try {
    openVolumeSource(dir / "gzcut.nrrd", &why);
    ADD_FAILURE() << "a cut gzip file opened";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gzip data"), std::string::npos) << e.what();
  }
}
