// LAOIO unit tests: synthetic DICOM series written with ITK GDCMImageIO (volume, light and PNG files:
// VolumeFileTests.cxx).
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/PackedVolume.h"
#include "LAOIO/DicomSeriesReader.h"
#include "LAOIO/IOInternal.h"
#include "LAOIO/VolumeIO.h"
#include "TestHelpers.h"

#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmWriter.h>
#include <gtest/gtest.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>
#include <itkNrrdImageIO.h>
#include <itkRGBPixel.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace lao;
using test::errorOf; // TestHelpers.h
using test::rotate;
using test::TempDir;

namespace {

// Default voxel pattern: distinct per (i, j, k) so any reordering shows, HU in [-1000, 499].
double defaultPattern(int i, int j, int k, const glm::dvec3&) {
  return (i * 7 + j * 13 + k * 101) % 1500 - 1000;
}

// A linear function of the LPS position: linear/bilinear interpolation reproduces it exactly.
double linearPattern(int, int, int, const glm::dvec3& p) {
  return 0.5 * p.x - 0.8 * p.y + 2.0 * p.z + 10.0;
}

struct Synth {
  std::string uid = "1.2.826.0.1.3680043.9.7777.1";
  std::string modality = "CT";
  std::string prefix = "img";
  int columns = 12, rows = 10, slices = 7;
  glm::dvec3 row{1, 0, 0}, col{0, 1, 0};
  double betweenRows = 0.8, betweenColumns = 0.7; // PixelSpacing[0], [1]
  glm::dvec3 origin{-20.0, 15.0, 30.0};
  std::vector<double> positions; // along the normal from origin; default k * 2.5
  glm::dvec3 shiftPerSlice{0.0}; // in-plane IPP displacement per slice (gantry tilt)
  double intercept = -1024, slope = 1;
  std::function<double(int, int, int, const glm::dvec3&)> value = defaultPattern;

  glm::dvec3 normal() const { return glm::normalize(glm::cross(row, col)); }
  double position(int k) const { return positions.empty() ? 2.5 * k : positions[k]; }
  glm::dvec3 ipp(int k) const { return origin + position(k) * normal() + double(k) * shiftPerSlice; }
  glm::dvec3 pixel(int i, int j, int k) const {
    return ipp(k) + i * betweenColumns * row + j * betweenRows * col;
  }
  std::int16_t hu(int i, int j, int k) const {
    return static_cast<std::int16_t>(std::lround(value(i, j, k, pixel(i, j, k))));
  }
  std::string fileName(int k) const { return cat(prefix, "_", fileIndex(k), ".dcm"); }
  // File names and instance numbers are deliberately out of position order.
  int fileIndex(int k) const {
    std::vector<int> perm(slices);
    for (int n = 0; n < slices; ++n) perm[n] = n;
    std::shuffle(perm.begin(), perm.end(), std::mt19937(42));
    return perm[k];
  }
};

std::string ds(const glm::dvec3& v) {
  return cat(std::setprecision(12), v.x, "\\", v.y, "\\", v.z);
}

void writeSlice(const Synth& s, int k, const std::string& file) {
  using Slice = itk::Image<std::int16_t, 2>;
  auto image = Slice::New();
  Slice::SizeType size;
  size[0] = s.columns;
  size[1] = s.rows;
  image->SetRegions(size);
  Slice::SpacingType spacing;
  spacing[0] = s.betweenColumns;
  spacing[1] = s.betweenRows;
  image->SetSpacing(spacing);
  image->Allocate();
  for (int j = 0; j < s.rows; ++j)
    for (int i = 0; i < s.columns; ++i) image->GetBufferPointer()[j * s.columns + i] = s.hu(i, j, k);

  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn(); // else GDCMImageIO replaces the series UID with a fresh one
  itk::MetaDataDictionary& d = io->GetMetaDataDictionary();
  const bool ct = s.modality == "CT";
  const auto put = [&](const char* tag, const std::string& v) {
    itk::EncapsulateMetaData<std::string>(d, tag, v);
  };
  put("0008|0016", ct ? "1.2.840.10008.5.1.4.1.1.2" : "1.2.840.10008.5.1.4.1.1.4");
  put("0008|0018", cat(s.uid, ".", k + 1));
  put("0008|0060", s.modality);
  put("0008|103e", "synthetic " + s.prefix);
  put("0010|0010", "Synthetic^Phantom");
  put("0020|000d", "1.2.826.0.1.3680043.9.7777.99");
  put("0020|000e", s.uid);
  put("0020|0052", "1.2.826.0.1.3680043.9.7777.98");
  put("0020|0013", cat(s.slices - k)); // InstanceNumber 1 = highest position, as in real scanners
  put("0020|0032", ds(s.ipp(k)));
  put("0020|0037", ds(s.row) + "\\" + ds(s.col));
  put("0028|0030", cat(std::setprecision(12), s.betweenRows, "\\", s.betweenColumns));
  if (ct) { // GDCMImageIO inverse-rescales the buffer: stored = (HU - intercept) / slope
    put("0028|1052", cat(s.intercept));
    put("0028|1053", cat(s.slope));
  }
  image->SetMetaDataDictionary(d);
  auto writer = itk::ImageFileWriter<Slice>::New();
  writer->SetImageIO(io);
  writer->SetInput(image);
  writer->SetFileName(file);
  writer->Update();
}

// GDCM replaces a non-orthonormal IOP by 1\0\0\0\1\0 when writing, so put it back in afterwards.
void patchOrientation(const std::string& file, const glm::dvec3& row, const glm::dvec3& col) {
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  ASSERT_TRUE(reader.Read());
  std::string iop = ds(row) + "\\" + ds(col);
  if (iop.size() % 2) iop += ' ';
  gdcm::DataElement de(gdcm::Tag(0x0020, 0x0037));
  de.SetVR(gdcm::VR::DS);
  de.SetByteValue(iop.c_str(), static_cast<std::uint32_t>(iop.size()));
  reader.GetFile().GetDataSet().Replace(de);
  gdcm::Writer writer;
  writer.SetFile(reader.GetFile());
  writer.SetFileName(file.c_str());
  ASSERT_TRUE(writer.Write());
}

void writeSeries(const Synth& s, const std::string& dir) {
  for (int k = 0; k < s.slices; ++k) writeSlice(s, k, (fs::path(dir) / s.fileName(k)).string());
}

void expectDirection(const Geometry& g, const Synth& s) {
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(g.direction[0][r], s.row[r], 1e-4);
    EXPECT_NEAR(g.direction[1][r], s.col[r], 1e-4);
    EXPECT_NEAR(g.direction[2][r], s.normal()[r], 1e-4);
  }
}

Synth oblique() {
  Synth s;
  s.row = rotate({1, 0, 0}, {1, 2, 3}, 25.0);
  s.col = rotate({0, 1, 0}, {1, 2, 3}, 25.0);
  return s;
}

} // namespace

// ---------------------------------------------------------------------------------------------- DICOM

TEST(DicomSeries, ShuffledObliqueSeriesReadsIdenticalVoxelsAndGeometry) {
  TempDir dir;
  const Synth s = oblique();
  writeSeries(s, dir.str());
  const LoadedVolume v = readDicomSeries(dir.str());
  const Geometry& g = v.volume.geometry;
  ASSERT_EQ(g.dims, glm::ivec3(s.columns, s.rows, s.slices));
  EXPECT_NEAR(g.spacing.x, s.betweenColumns, 1e-4); // PixelSpacing[1]
  EXPECT_NEAR(g.spacing.y, s.betweenRows, 1e-4);    // PixelSpacing[0]
  EXPECT_NEAR(g.spacing.z, 2.5, 1e-4);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.origin[a], s.ipp(0)[a], 1e-4);
  expectDirection(g, s);
  int mismatches = 0;
  for (int k = 0; k < s.slices; ++k)
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.columns; ++i) mismatches += v.volume.at(i, j, k) != s.hu(i, j, k);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(v.seriesUid, s.uid);
  EXPECT_EQ(v.modality, "CT");
  EXPECT_TRUE(v.warnings.empty()) << v.warnings.front();
}

TEST(DicomSeries, FilesAreSortedByPositionNotNameOrInstanceNumber) {
  TempDir dir;
  const Synth s = oblique();
  writeSeries(s, dir.str());
  const auto series = listDicomSeries(dir.str());
  ASSERT_EQ(series.size(), 1u);
  ASSERT_EQ(series[0].files.size(), std::size_t(s.slices));
  for (int k = 0; k < s.slices; ++k) EXPECT_EQ(fs::path(series[0].files[k]).filename(), s.fileName(k)) << k;
  EXPECT_EQ(series[0].rows, s.rows);
  EXPECT_EQ(series[0].columns, s.columns);
  EXPECT_EQ(series[0].modality, "CT");
}

TEST(DicomSeries, RescaleSlopeAndInterceptGiveHU) {
  TempDir dir;
  Synth s;
  s.slope = 2.0;
  s.intercept = -1000.0;
  s.value = [](int i, int j, int k, const glm::dvec3&) {
    return 2.0 * ((i * 7 + j * 13 + k * 101) % 700) - 1000;
  };
  writeSeries(s, dir.str());
  auto io = itk::GDCMImageIO::New(); // the file really carries the rescale, so stored != HU
  io->SetFileName(dir / s.fileName(0));
  io->ReadImageInformation();
  EXPECT_DOUBLE_EQ(io->GetRescaleSlope(), 2.0);
  EXPECT_DOUBLE_EQ(io->GetRescaleIntercept(), -1000.0);
  const LoadedVolume v = readDicomSeries(dir.str());
  for (int k = 0; k < s.slices; ++k) EXPECT_EQ(v.volume.at(3, 4, k), s.hu(3, 4, k));
  EXPECT_EQ(v.volume.at(0, 0, 0), -1000);
}

// Read slice by slice (openVolumeSource on the folder, one file at a time): the same voxels, geometry,
// warnings and block pyramid as the whole read, on an oblique, shuffled series with a rescale and sides
// that are not multiples of a block.
TEST(DicomSeries, ReadSliceBySliceItIsTheWholeRead) {
  TempDir dir;
  Synth s = oblique();
  s.columns = 37;
  s.rows = 33;
  s.slices = 19;
  s.slope = 2.0;
  s.intercept = -1000.0;
  s.value = [](int i, int j, int k, const glm::dvec3&) {
    return 2.0 * ((i * 7 + j * 13 + k * 101) % 700) - 1000;
  };
  writeSeries(s, dir.str());
  const LoadedVolume whole = readDicomSeries(dir.str());
  std::string why;
  std::vector<std::string> warnings = {"not replaced"};
  const auto source = openVolumeSource(dir.str(), &why, {}, &warnings);
  ASSERT_TRUE(source) << why;
  EXPECT_TRUE(source->geometry().sameGrid(whole.volume.geometry, 0.0));
  EXPECT_EQ(warnings, whole.warnings);
  const std::size_t plane = std::size_t(s.columns) * s.rows;
  std::vector<std::int16_t> slices(whole.volume.voxels.size());
  source->readSlices(0, 5, slices.data()); // in two slabs
  source->readSlices(5, s.slices, slices.data() + 5 * plane);
  EXPECT_EQ(slices, whole.volume.voxels);
  const BlockPyramid a(whole.volume), b(source);
  ASSERT_EQ(a.blockCount(), b.blockCount());
  ASSERT_EQ(a.blockCount(), 3 * 3 * 2);
  std::vector<std::uint8_t> levels(a.blockCount(), 0);
  for (int k = 0; k < a.blockCount(); ++k) {
    EXPECT_EQ(a.minimum(k), b.minimum(k)) << k;
    EXPECT_EQ(a.maximum(k), b.maximum(k)) << k;
    levels[k] = static_cast<std::uint8_t>(k % 3);
  }
  EXPECT_EQ(PackedVolume(a, levels).atlas(), PackedVolume(b, levels).atlas());
  // A .dcm file names its folder's series, as readVolume reads it.
  const auto fromFile = openVolumeSource((dir / s.fileName(0)), &why);
  ASSERT_TRUE(fromFile) << why;
  EXPECT_TRUE(fromFile->geometry().sameGrid(whole.volume.geometry, 0.0));
}

TEST(DicomSeries, MissingFolderIsNamed) {
  const std::string m = errorOf([] { readDicomSeries("/nonexistent/laoio/ct"); });
  EXPECT_CONTAINS(m, "/nonexistent/laoio/ct");
  EXPECT_CONTAINS(m, "does not exist");
}

TEST(DicomSeries, EmptyFolderIsRefused) {
  TempDir dir;
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, dir.str());
  EXPECT_CONTAINS(m, "empty");
}

TEST(DicomSeries, FolderWithoutDicomFilesIsRefused) {
  TempDir dir;
  std::ofstream(dir / "notes.txt") << "not a DICOM file\n";
  std::ofstream(dir / "fake.dcm") << "also not DICOM";
  testing::internal::CaptureStderr();
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_CONTAINS(m, dir.str());
  EXPECT_CONTAINS(m, "no DICOM files among the 2 files");
  EXPECT_EQ(printed, "") << "only our error should say it, not an ITK warning before it";
  EXPECT_TRUE(itk::Object::GetGlobalWarningDisplay()) << "ITK's warning switch must be restored";
}

TEST(DicomSeries, MissingSliceReportsGapPositionsAndNeighbours) {
  TempDir dir;
  const Synth s;
  writeSeries(s, dir.str());
  fs::remove(dir / s.fileName(3)); // positions 5.0 and 10.0 mm around the hole (origin . normal = 30)
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, "1 slice(s) missing");
  EXPECT_CONTAINS(m, "gap of 5 mm");
  EXPECT_CONTAINS(m, "35 mm ('" + s.fileName(2) + "')");
  EXPECT_CONTAINS(m, "40 mm ('" + s.fileName(4) + "')");
  EXPECT_CONTAINS(m, "ReadOptions::resample");
}

TEST(DicomSeries, NonUniformSpacingReportsGapsAndResampleHint) {
  TempDir dir;
  Synth s;
  s.slices = 6;
  s.positions = {0, 2, 4, 7, 9, 11};
  writeSeries(s, dir.str());
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, dir.str());
  EXPECT_CONTAINS(m, "non-uniform slice spacing (median 2 mm");
  EXPECT_CONTAINS(m, "gap of 3 mm between 34 mm");
  EXPECT_CONTAINS(m, "--resample");
}

TEST(DicomSeries, GantryTiltIsRefused) {
  TempDir dir;
  Synth s;
  s.shiftPerSlice = 0.4 * s.col;
  writeSeries(s, dir.str());
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, "gantry tilt");
  EXPECT_CONTAINS(m, "displaced 2.4 mm"); // slice 6 vs slice 0
  EXPECT_CONTAINS(m, "ReadOptions::resample");
}

TEST(DicomSeries, NonOrthogonalOrientationIsRefused) {
  TempDir dir;
  Synth s;
  writeSeries(s, dir.str());
  for (int k = 0; k < s.slices; ++k)
    patchOrientation(dir / s.fileName(k), s.row, glm::normalize(glm::dvec3(0.1, 1.0, 0.0)));
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, "not orthonormal");
  EXPECT_CONTAINS(m, "ReadOptions::resample");
}

TEST(DicomSeries, NonOrthogonalSeriesResampledMatchesAnalyticPattern) {
  TempDir dir;
  Synth s;
  s.col = glm::normalize(glm::dvec3(0.1, 1.0, 0.0)); // sheared in-plane axes (true pixel positions)
  s.value = linearPattern;
  writeSeries(s, dir.str());
  for (int k = 0; k < s.slices; ++k) patchOrientation(dir / s.fileName(k), s.row, s.col);
  ReadOptions o;
  o.resample = true;
  const LoadedVolume v = readDicomSeries(dir.str(), o);
  const Geometry& g = v.volume.geometry;
  EXPECT_NEAR(g.direction[1][0], 0.0, 1e-9); // column axis made orthogonal to the row axis
  EXPECT_NEAR(g.direction[1][1], 1.0, 1e-9);
  int inside = 0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 q = g.indexToPhysical(glm::dvec3(i, j, k)) - s.ipp(k);
        const double b = q.y / (s.col.y * s.betweenRows),
                     a = (q.x - b * s.betweenRows * s.col.x) / s.betweenColumns;
        if (a < 1e-6 || b < 1e-6 || a > s.columns - 1 - 1e-6 || b > s.rows - 1 - 1e-6) continue;
        ++inside;
        ASSERT_NEAR(v.volume.at(i, j, k), linearPattern(0, 0, 0, g.indexToPhysical(glm::dvec3(i, j, k))),
                    1.0);
      }
  EXPECT_GT(inside, s.columns * s.rows * s.slices / 2);
  EXPECT_CONTAINS(v.warnings.at(0), "not orthonormal");
}

TEST(DicomSeries, UnreadableDicomBesideSeriesIsAWarning) {
  TempDir dir;
  const Synth s;
  writeSeries(s, dir.str());
  std::ofstream(dir / "broken.dcm") << "not really DICOM";
  std::ofstream(dir / "README.txt") << "notes beside the series are not worth a warning";
  const LoadedVolume v = readDicomSeries(dir.str());
  EXPECT_EQ(v.volume.dims().z, s.slices);
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_CONTAINS(v.warnings[0], "1 file(s)");
  EXPECT_CONTAINS(v.warnings[0], "broken.dcm");
}

// A slice whose "DICM" moved two bytes (no Part 10 file then: GDCM reads it as a raw data set) with an
// element that cannot fit in the 2.4 kB file (fuzz finding: GDCM allocated 1.3 GB and took 7 s). It is left
// out before GDCM sees it, like any stray file, and named as not readable.
TEST(DicomSeries, RawDataSetClaimingMoreThanTheFileIsLeftOut) {
  TempDir dir;
  const Synth s;
  writeSeries(s, dir.str());
  fs::copy_file(fs::path(LAO_FUZZ_REGRESSIONS) / "FuzzDicom" / "raw-data-set-huge-claim.dcm",
                dir / "shifted.dcm");
  EXPECT_CONTAINS(detail::damagedRawDataSet(dir / "shifted.dcm"),
                  "element (0000,4944) at byte 128 claims 150851 bytes, but the file ends at byte 2378");
  EXPECT_EQ(detail::damagedRawDataSet(dir / s.fileName(0)), "") << "a Part 10 slice is not a raw data set";
  std::ofstream(dir / "README.txt") << "ab"; // shorter than an element header: nothing to claim
  EXPECT_EQ(detail::damagedRawDataSet(dir / "README.txt"), "");
  const LoadedVolume v = readDicomSeries(dir.str());
  EXPECT_EQ(v.volume.dims().z, s.slices);
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_CONTAINS(v.warnings[0], "shifted.dcm");
}

TEST(DicomSeries, TiltedSeriesResampledMatchesAnalyticPattern) {
  TempDir dir;
  Synth s = oblique();
  s.slices = 9;
  s.shiftPerSlice = 0.5 * s.betweenRows * s.col; // half a row per slice, 4 rows over the stack
  s.value = linearPattern;
  writeSeries(s, dir.str());
  ReadOptions o;
  o.resample = true;
  const LoadedVolume v = readDicomSeries(dir.str(), o);
  const Geometry& g = v.volume.geometry;
  ASSERT_EQ(g.dims, glm::ivec3(s.columns, s.rows + 4, s.slices));
  EXPECT_NEAR(g.spacing.x, s.betweenColumns, 1e-4);
  EXPECT_NEAR(g.spacing.y, s.betweenRows, 1e-4);
  EXPECT_NEAR(g.spacing.z, 2.5, 1e-4);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.origin[a], s.ipp(0)[a], 1e-4);
  expectDirection(g, s);
  std::int16_t background = 32767;
  for (int k = 0; k < s.slices; ++k)
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.columns; ++i) background = std::min(background, s.hu(i, j, k));
  int inside = 0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const double row = j - 0.5 * k; // row of slice k under this voxel
        if (row >= 0 && row <= s.rows - 1) {
          ++inside;
          const glm::dvec3 p = g.indexToPhysical(glm::dvec3(i, j, k));
          ASSERT_NEAR(v.volume.at(i, j, k), linearPattern(0, 0, 0, p), 1.0) << i << "," << j << "," << k;
        } else {
          ASSERT_EQ(v.volume.at(i, j, k), background) << i << "," << j << "," << k;
        }
      }
  EXPECT_EQ(inside, s.columns * (s.rows * 5 + (s.rows - 1) * 4)); // odd slices fall between output rows
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_CONTAINS(v.warnings[0], "resampled");
  EXPECT_CONTAINS(v.warnings[0], "gantry tilt");
}

TEST(DicomSeries, NonUniformSeriesResampledInterpolatesBetweenSlices) {
  TempDir dir;
  Synth s;
  s.slices = 6;
  s.positions = {0, 2, 4, 7, 9, 11};
  s.value = linearPattern;
  writeSeries(s, dir.str());
  ReadOptions o;
  o.resample = true;
  const LoadedVolume v = readDicomSeries(dir.str(), o);
  const Geometry& g = v.volume.geometry;
  ASSERT_EQ(g.dims, glm::ivec3(s.columns, s.rows, 6)); // planes at 0, 2, ..., 10 mm: median spacing
  EXPECT_NEAR(g.spacing.z, 2.0, 1e-6);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.origin[a], s.ipp(0)[a], 1e-4);
  double worst = 0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        worst = std::max(worst, std::abs(v.volume.at(i, j, k) -
                                         linearPattern(0, 0, 0, g.indexToPhysical(glm::dvec3(i, j, k)))));
  EXPECT_LE(worst, 1.0); // stored values are rounded (0.5) and the result is rounded again (0.5)
  EXPECT_CONTAINS(v.warnings.at(0), "non-uniform");
}

TEST(DicomSeries, NonCTModalityIsAWarning) {
  TempDir dir;
  Synth s;
  s.modality = "MR";
  writeSeries(s, dir.str());
  const LoadedVolume v = readDicomSeries(dir.str());
  EXPECT_EQ(v.modality, "MR");
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_CONTAINS(v.warnings[0], "modality 'MR', not CT");
  EXPECT_EQ(v.volume.at(2, 3, 4), s.hu(2, 3, 4));
}

TEST(DicomSeries, VolumeOverBudgetIsRefused) {
  TempDir dir;
  const Synth s;
  writeSeries(s, dir.str());
  ReadOptions o;
  o.maxBytes = 1024; // the series needs 12*10*7*2 = 1680 bytes as int16, 6 a voxel while read through float
  const std::string m = errorOf([&] { readDicomSeries(dir.str(), o); });
  EXPECT_CONTAINS(m, "12 x 10 x 7 voxels");
  EXPECT_CONTAINS(m, "need about 0.00481 MiB to be read (6 bytes a voxel: a float copy while converting to "
                     "int16), over the limit of 0.000977 MiB");
  EXPECT_CONTAINS(m, "maxBytes");
}

namespace {
void writeTwoSeries(const std::string& dir, Synth& big, Synth& small) {
  big.uid = "1.2.826.0.1.3680043.9.7777.10";
  big.prefix = "big";
  small.uid = "1.2.826.0.1.3680043.9.7777.20";
  small.prefix = "small";
  small.slices = 4;
  small.value = [](int i, int j, int k, const glm::dvec3&) { return 100.0 + i + j + k; };
  writeSeries(big, dir);
  writeSeries(small, dir);
}
} // namespace

TEST(DicomSeries, TwoSeriesAreListedLargestFirst) {
  TempDir dir;
  Synth big, small;
  writeTwoSeries(dir.str(), big, small);
  const auto list = listDicomSeries(dir.str());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].uid, big.uid);
  EXPECT_EQ(list[0].sliceCount, 7u);
  EXPECT_EQ(list[1].uid, small.uid);
  EXPECT_EQ(list[1].sliceCount, 4u);
  EXPECT_EQ(list[1].description, "synthetic small");
}

TEST(DicomSeries, DefaultPicksSeriesWithMostSlices) {
  TempDir dir;
  Synth big, small;
  writeTwoSeries(dir.str(), big, small);
  const LoadedVolume v = readDicomSeries(dir.str());
  EXPECT_EQ(v.seriesUid, big.uid);
  EXPECT_EQ(v.volume.dims().z, 7);
  ASSERT_FALSE(v.warnings.empty());
  EXPECT_CONTAINS(v.warnings[0], "holds 2 series");
}

TEST(DicomSeries, SeriesUidPicksTheOtherSeries) {
  TempDir dir;
  Synth big, small;
  writeTwoSeries(dir.str(), big, small);
  ReadOptions o;
  o.seriesUid = small.uid;
  const LoadedVolume v = readDicomSeries(dir.str(), o);
  EXPECT_EQ(v.seriesUid, small.uid);
  EXPECT_EQ(v.volume.dims().z, 4);
  EXPECT_EQ(v.volume.at(1, 2, 3), 106);
}

TEST(DicomSeries, UnknownSeriesUidListsAvailableSeries) {
  TempDir dir;
  Synth big, small;
  writeTwoSeries(dir.str(), big, small);
  ReadOptions o;
  o.seriesUid = "1.2.3.4";
  const std::string m = errorOf([&] { readDicomSeries(dir.str(), o); });
  EXPECT_CONTAINS(m, "'1.2.3.4'");
  EXPECT_CONTAINS(m, big.uid + " (CT, 7 slices");
  EXPECT_CONTAINS(m, small.uid + " (CT, 4 slices");
}

TEST(DicomSeries, CorruptSliceIsNamed) {
  TempDir dir;
  Synth s;
  s.columns = s.rows = 64;
  writeSeries(s, dir.str());
  const std::string bad = dir / s.fileName(2);
  const auto size = fs::file_size(bad);
  fs::resize_file(bad, size - 4000); // cut into the pixel data (64 x 64 x 2 bytes, the file's last element)
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, "'" + s.fileName(2) + "' is damaged (its pixel data at byte ");
  EXPECT_CONTAINS(m, "needs 8192 bytes, but the file ends at byte " + std::to_string(size - 4000) +
                         ": it is truncated)");
}

// A slice copied under another name: one line naming both files and the position, GDCM's own report quiet.
TEST(DicomSeries, DuplicatedSliceNamesBothFiles) {
  TempDir dir;
  Synth s;
  writeSeries(s, dir.str());
  fs::copy_file(dir / s.fileName(3), dir / "copy.dcm");
  std::ostringstream gdcmText;
  gdcm::Trace::SetErrorStream(gdcmText); // would GDCM still print? it goes here, not to the user
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  gdcm::Trace::SetErrorStream(std::cerr);
  EXPECT_CONTAINS(m, "'copy.dcm'");
  EXPECT_CONTAINS(m, s.fileName(3));
  EXPECT_CONTAINS(m, "same position");
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

// One slice of another size: refused, naming it and both sizes.
TEST(DicomSeries, MixedImageSizesAreRefused) {
  TempDir dir;
  Synth s;
  writeSeries(s, dir.str());
  Synth wide = s;
  wide.columns = 16;
  writeSlice(wide, 2, dir / s.fileName(2)); // replaces slice 2
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, s.fileName(2));
  EXPECT_CONTAINS(m, "16");
  EXPECT_CONTAINS(m, "12");
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

// Colour (RGB) pixels are not CT: refused in one line.
TEST(DicomSeries, RGBSeriesIsRefused) {
  TempDir dir;
  Synth s;
  using RGBSlice = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  for (int k = 0; k < 3; ++k) {
    auto image = RGBSlice::New();
    RGBSlice::SizeType size;
    size[0] = s.columns;
    size[1] = s.rows;
    image->SetRegions(size);
    image->Allocate();
    image->FillBuffer(itk::RGBPixel<unsigned char>(static_cast<unsigned char>(40 * k)));
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    itk::MetaDataDictionary& d = io->GetMetaDataDictionary();
    itk::EncapsulateMetaData<std::string>(d, "0008|0060", "OT");
    itk::EncapsulateMetaData<std::string>(d, "0020|000e", s.uid);
    itk::EncapsulateMetaData<std::string>(d, "0020|0032", ds(s.ipp(k)));
    itk::EncapsulateMetaData<std::string>(d, "0020|0037", ds(s.row) + "\\" + ds(s.col));
    image->SetMetaDataDictionary(d);
    auto writer = itk::ImageFileWriter<RGBSlice>::New();
    writer->SetImageIO(io);
    writer->SetInput(image);
    writer->SetFileName(dir / cat("rgb", k, ".dcm"));
    writer->Update();
  }
  const std::string m = errorOf([&] { readDicomSeries(dir.str()); });
  EXPECT_CONTAINS(m, "3 samples per pixel (RGB)");
  EXPECT_CONTAINS(m, "rgb");
  EXPECT_CONTAINS(m, dir.str());
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(DicomSeries, ReadVolumeOnOneFileLoadsItsSeries) {
  TempDir dir;
  Synth big, small;
  writeTwoSeries(dir.str(), big, small);
  const LoadedVolume v = readVolume(dir / small.fileName(0));
  EXPECT_EQ(v.seriesUid, small.uid);
  EXPECT_EQ(v.volume.dims().z, 4);
}
