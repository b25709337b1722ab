// LAOIO unit tests of volume, light-volume and PNG files: round trips, atomic writes, the reader's memory
// check and the light written slab by slab.
#include "LAOIO/VolumeIO.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkNrrdImageIO.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace lao;
using test::errorOf;
using test::rotate;
using test::TempDir;

namespace {
Volume obliqueVolume() {
  Geometry g;
  g.dims = {5, 4, 3};
  g.spacing = {0.7, 0.9, 2.5};
  g.origin = {-12.5, 30.25, 7.0};
  const glm::dvec3 row = rotate({1, 0, 0}, {1, 2, 3}, 25.0), col = rotate({0, 1, 0}, {1, 2, 3}, 25.0);
  g.direction = glm::dmat3(row, col, glm::normalize(glm::cross(row, col)));
  Volume v(g);
  for (std::size_t n = 0; n < v.voxels.size(); ++n)
    v.voxels[n] = static_cast<std::int16_t>(int(n) * 397 - 20000);
  return v;
}

void expectSameVolume(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims(), b.dims());
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(a.geometry.spacing[r], b.geometry.spacing[r], 1e-4);
    EXPECT_NEAR(a.geometry.origin[r], b.geometry.origin[r], 1e-4);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.geometry.direction[c][r], b.geometry.direction[c][r], 1e-4);
  }
  EXPECT_EQ(a.voxels, b.voxels);
}

std::vector<std::string> listNames(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
} // namespace

class VolumeRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(VolumeRoundTrip, KeepsVoxelsAndGeometry) {
  TempDir dir;
  const Volume v = obliqueVolume();
  const std::string file = dir / (std::string("vol") + GetParam());
  writeVolume(v, file);
  const LoadedVolume back = readVolume(file);
  expectSameVolume(v, back.volume);
  EXPECT_EQ(back.source, file);
  EXPECT_EQ(listNames(dir.str()), std::vector<std::string>{"vol" + std::string(GetParam())}); // no temp left
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeRoundTrip, ::testing::Values(".nrrd", ".mha", ".nii", ".nii.gz"),
                         [](const auto& info) {
                           std::string n = info.param + 1;
                           std::replace(n.begin(), n.end(), '.', '_');
                           return n;
                         });

TEST(VolumeFiles, NrrdRecordsLPSSpace) {
  TempDir dir;
  writeVolume(obliqueVolume(), dir / "v.nrrd");
  std::ifstream in(dir / "v.nrrd", std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(in)), {});
  EXPECT_CONTAINS(header.substr(0, 1000), "space: left-posterior-superior");
}

TEST(VolumeFiles, ValuesOutsideInt16AreRefused) {
  TempDir dir;
  using F = itk::Image<float, 3>;
  auto image = F::New();
  F::SizeType size;
  size.Fill(2);
  image->SetRegions(size);
  image->Allocate();
  image->FillBuffer(0.0f);
  image->GetBufferPointer()[7] = 40000.0f;
  auto writer = itk::ImageFileWriter<F>::New();
  writer->SetInput(image);
  writer->SetFileName(dir / "big.nrrd");
  writer->SetImageIO(itk::NrrdImageIO::New());
  writer->Update();
  const std::string m = errorOf([&] { readVolumeFile(dir / "big.nrrd"); });
  EXPECT_CONTAINS(m, "big.nrrd");
  EXPECT_CONTAINS(m, "value 40000 at voxel (1, 1, 1)");
  EXPECT_CONTAINS(m, "int16");
}

TEST(VolumeFiles, MissingFileIsNamed) {
  const std::string m = errorOf([] { readVolume("/nonexistent/laoio/v.nrrd"); });
  EXPECT_CONTAINS(m, "'/nonexistent/laoio/v.nrrd' does not exist");
}

TEST(VolumeFiles, UnreadableFileIsNamed) {
  TempDir dir;
  std::ofstream(dir / "junk.nrrd") << "this is not NRRD";
  const std::string m = errorOf([&] { readVolume(dir / "junk.nrrd"); });
  EXPECT_CONTAINS(m, "junk.nrrd");
}

TEST(VolumeFiles, WriteIntoMissingFolderFails) {
  const std::string m = errorOf([] { writeVolume(obliqueVolume(), "/nonexistent/laoio/out.nrrd"); });
  EXPECT_CONTAINS(m, "'/nonexistent/laoio/out.nrrd'");
  EXPECT_CONTAINS(m, "does not exist");
}

TEST(VolumeFiles, WriteUnderAFileFailsAndLeavesNothing) {
  TempDir dir;
  std::ofstream(dir / "plain") << "x";
  const std::string m = errorOf([&] { writeVolume(obliqueVolume(), dir / "plain/out.nrrd"); });
  EXPECT_CONTAINS(m, "plain/out.nrrd");
  EXPECT_EQ(listNames(dir.str()), std::vector<std::string>{"plain"});
}

TEST(VolumeFiles, OverwriteReplacesAtomically) {
  TempDir dir;
  Volume v = obliqueVolume();
  writeVolume(v, dir / "v.mha");
  v.voxels[0] = 1234;
  writeVolume(v, dir / "v.mha");
  EXPECT_EQ(readVolume(dir / "v.mha").volume.voxels[0], 1234);
  EXPECT_EQ(listNames(dir.str()), std::vector<std::string>{"v.mha"});
}

TEST(VolumeFiles, DetachedHeaderWriteIsRefused) {
  TempDir dir;
  const std::string m = errorOf([&] { writeVolume(obliqueVolume(), dir / "v.nhdr"); });
  EXPECT_CONTAINS(m, ".nhdr");
  EXPECT_TRUE(listNames(dir.str()).empty());
}

TEST(LightVolumeFiles, NrrdRoundTripKeepsVectorsAndGeometry) {
  TempDir dir;
  LightVolume l(obliqueVolume().geometry);
  for (std::size_t n = 0; n < l.voxels.size(); ++n)
    l.voxels[n] = glm::vec3(0.01f * n, 1.0f - 0.02f * n, 0.5f);
  writeLightVolume(l, dir / "light.nrrd");
  const LightVolume back = readLightVolume(dir / "light.nrrd");
  ASSERT_TRUE(back.geometry.sameGrid(l.geometry, 1e-4));
  for (std::size_t n = 0; n < l.voxels.size(); ++n)
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(back.voxels[n][c], l.voxels[n][c]);
  EXPECT_EQ(listNames(dir.str()), std::vector<std::string>{"light.nrrd"});
  std::ifstream in(dir / "light.nrrd", std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(in)), {});
  header = header.substr(0, header.find("\n\n"));
  EXPECT_CONTAINS(header, "kinds: vector domain domain domain"); // Slicer: vector volume
  EXPECT_CONTAINS(header, "space: left-posterior-superior");
}

TEST(LightVolumeFiles, ScalarFileIsRefused) {
  TempDir dir;
  writeVolume(obliqueVolume(), dir / "v.nrrd");
  const std::string m = errorOf([&] { readLightVolume(dir / "v.nrrd"); });
  EXPECT_CONTAINS(m, "1 components per voxel, expected 3");
}

TEST(PngFiles, RoundTripKeepsPixelsTopRowFirst) {
  TempDir dir;
  RGBImage img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = std::uint8_t(x * 30), p[1] = std::uint8_t(y * 50), p[2] = std::uint8_t(255 - x - y);
    }
  writePng(img, dir / "shot.png");
  const RGBImage back = readPng(dir / "shot.png");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_EQ(listNames(dir.str()), std::vector<std::string>{"shot.png"});
}

TEST(PngFiles, NonPngIsRefused) {
  TempDir dir;
  std::ofstream(dir / "x.png") << "nope";
  EXPECT_CONTAINS(errorOf([&] { readPng(dir / "x.png"); }), "x.png");
  EXPECT_CONTAINS(errorOf([&] { writePng(RGBImage(2, 2), dir / "x.jpg"); }), "expected a .png");
}

// The slab writer's file is the light volume, read back by ITK exactly, whatever the slab size.
TEST(LightVolumeFiles, SlabBySlabEqualsTheWholeVolume) {
  TempDir dir;
  Geometry g;
  g.dims = {5, 4, 7};
  g.spacing = {0.5, 0.75, 2.0};
  g.origin = {-3.0, 4.5, 10.0};
  g.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  LightVolume light(g);
  for (std::size_t n = 0; n < light.voxels.size(); ++n)
    light.voxels[n] = glm::vec3(0.01f * n, 1.0f - 0.002f * n, std::sin(float(n)));
  const std::size_t plane = 5 * 4;
  const std::string path = dir.str() + "/light.nrrd";
  int calls = 0;
  writeLightVolumeSlabs(g, 3,
                        [&](int z0, int z1, glm::vec3* out) {
                          ++calls;
                          EXPECT_LE(z1 - z0, 3);
                          std::copy(light.voxels.begin() + plane * z0, light.voxels.begin() + plane * z1,
                                    out);
                        },
                        path, {{"lao_traced", "all voxels"}});
  EXPECT_EQ(calls, 3); // 3 + 3 + 1 slices
  const LightVolume back = readLightVolume(path);
  EXPECT_TRUE(back.geometry.sameGrid(g, 1e-12));
  EXPECT_EQ(back.voxels, light.voxels);
  std::ifstream in(path, std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(in)), {});
  EXPECT_CONTAINS(header.substr(0, 600), "lao_traced:=all voxels");
  EXPECT_THROW(writeLightVolumeSlabs(g, 3, {}, dir.str() + "/light.nhdr"), Error);
}

// An int16 volume written slab by slab (raw .nrrd, .mha) reads back through ITK as the whole volume: the
// voxels, and the oblique geometry (MetaImage's TransformMatrix order, NRRD's space directions).
TEST(VolumeFiles, SlabBySlabEqualsTheWholeVolume) {
  TempDir dir;
  const Volume v = obliqueVolume();
  const std::size_t plane = static_cast<std::size_t>(v.dims().x) * v.dims().y;
  for (const char* ext : {".nrrd", ".mha"}) {
    const std::string path = dir / (std::string("slabs") + ext);
    int calls = 0;
    writeVolumeSlabs(
        v.geometry, 2,
        [&](int z0, int z1, std::int16_t* out) {
          ++calls;
          EXPECT_LE(z1 - z0, 2);
          std::copy(v.voxels.begin() + plane * z0, v.voxels.begin() + plane * z1, out);
        },
        path);
    EXPECT_EQ(calls, 2) << ext; // 2 + 1 slices
    expectSameVolume(v, readVolume(path).volume);
    std::ifstream in(path, std::ios::binary);
    std::string header((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(header.size(), header.find(ext == std::string(".nrrd") ? "\n\n" : "LOCAL\n") +
                                 (ext == std::string(".nrrd") ? 2 : 6) + v.voxels.size() * 2)
        << ext << ": the header, then the voxels uncompressed";
  }
  EXPECT_EQ(listNames(dir.str()), (std::vector<std::string>{"slabs.mha", "slabs.nrrd"})); // no temp left
  EXPECT_THROW(writeVolumeSlabs(v.geometry, 2, {}, dir / "x.nii.gz"), Error);
  EXPECT_FALSE(writesSlabs("x.nii"));
}

// An int16 file is read straight into the volume (2 B a voxel); any other type through float (6 B).
TEST(VolumeFile, BudgetCountsTheReadersOwnCopy) {
  TempDir dir;
  Geometry g;
  g.dims = {16, 16, 16}; // 8 KiB as int16
  Volume v(g, std::int16_t(100));
  v.at(3, 4, 5) = -1234;
  const std::string shorts = dir.str() + "/v.nrrd";
  writeVolume(v, shorts);
  ReadOptions o;
  o.maxBytes = 2 * 8192; // room for int16 (8 KiB), not for a float copy beside it (24 KiB)
  const LoadedVolume back = readVolumeFile(shorts, o);
  EXPECT_EQ(back.volume.at(3, 4, 5), -1234);
  EXPECT_EQ(back.volume.at(0, 0, 0), 100);
  EXPECT_TRUE(back.volume.geometry.sameGrid(g));
  const std::string floats = dir.str() + "/f.nrrd";
  std::ofstream(floats) << "NRRD0004\ntype: float\ndimension: 3\nsizes: 16 16 16\nencoding: raw\n"
                           "endian: little\n\n"
                        << std::string(16 * 16 * 16 * 4, '\0');
  EXPECT_CONTAINS(errorOf([&] { readVolumeFile(floats, o); }), "need about 0.0234 MiB to be read (6 bytes");
  o.maxBytes = 6 * 4096;
  EXPECT_EQ(readVolumeFile(floats, o).volume.at(7, 7, 7), 0);
}
