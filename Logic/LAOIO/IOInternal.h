#pragma once
// Private to LAOIO: the pieces the DICOM scanner, the DICOM reader and VolumeIO share.
#include "LAOCore/VolumeSource.h"
#include "LAOIO/DicomSeriesReader.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace lao {
class Error;
}

namespace lao::detail {

// A library's report (ITK's exception text with Teem's chain of "[nrrd]" lines, GDCM's traces) as one
// line in words: "axis 2 has size 0, expected at least 1 voxel", "data ends after 3390 of 8192 bytes".
std::string libraryCause(const std::string& libraryText);
// Error("<what>: <cause>") carrying the whole report as its detail (printed with --verbose only).
Error readError(const std::string& what, const std::string& libraryText);

// While it lives, GDCM's error and warning traces (which it prints to std::cerr itself, e.g. "position is
// not unique" for a duplicated slice) go to `captured` instead; the project reports its own line.
struct QuietLibraries {
  QuietLibraries();
  ~QuietLibraries();
  QuietLibraries(const QuietLibraries&) = delete;
  QuietLibraries& operator=(const QuietLibraries&) = delete;
  std::ostringstream captured;
};

// Header fields of one DICOM file that decide where its pixels lie.
struct SliceHeader {
  std::string file;
  glm::dvec3 ipp{0.0};                   // ImagePositionPatient (0020,0032), LPS mm
  glm::dvec3 row{1, 0, 0}, col{0, 1, 0}; // ImageOrientationPatient (0020,0037) [0..2], [3..5]
  glm::dvec2 pixelSpacing{1.0};          // (0028,0030) as stored: [0] between rows, [1] between columns
  int rows = 0, columns = 0;
  int samples = 1;         // SamplesPerPixel (0028,0002): 1 for CT, 3 for RGB
  std::string photometric; // PhotometricInterpretation (0028,0004)
  bool hasIpp = false, hasIop = false, hasPixelSpacing = false;
  double position = 0.0; // dot(ipp, normal), the sort key
};

struct SeriesScan {
  DicomSeriesInfo info;
  std::vector<SliceHeader> slices; // sorted like info.files
  std::string folder;
  std::vector<std::string> ignoredFiles; // DICOM-looking files in the folder that no series claimed
};

// Throws for a missing/empty folder or one without DICOM files; series largest first.
std::vector<SeriesScan> scanDicomFolder(const std::string& folder);

// Where the voxels of a series go: either a plain stack (slice k -> plane k) or a resampled grid.
struct SeriesLayout {
  Geometry geometry;
  bool resample = false;
  std::string resampleReason; // what made the stack irregular (empty when not resampled)
};

// Checks the stack (consistent sizes, orthonormal IOP, duplicates, tilt, gaps) and throws lao::Error for
// an irregular stack unless resample is allowed.
SeriesLayout planSeriesLayout(const SeriesScan& series, bool allowResample);

// Resamples sorted slices (rows*columns floats each, in slice order) onto layout.geometry: linear between
// the two slices bracketing each output point along the normal, bilinear in each slice at the foot of the
// point on that slice's plane. Points outside every slice get `background`.
std::vector<float> resampleSlices(const float* slices, const SeriesScan& series, const Geometry& out,
                                  float background);

// The chosen series read slice by slice (VolumeSource); null with the reason when its stack needs
// resampling. The reader's warnings go to *warnings when given.
std::shared_ptr<const VolumeSource> openDicomSource(const std::string& folder, const std::string& seriesUid,
                                                    std::string* why, std::vector<std::string>* warnings);

// Rounds to the nearest integer and checks it fits int16; names source and the voxel otherwise.
std::vector<std::int16_t> toInt16(const float* values, std::size_t count, const glm::ivec3& dims,
                                  const std::string& source);

constexpr double kFloatReadBytes = 6.0; // a float image and the int16 volume made from it
// Throws when dims need more than options.maxBytes at options.bytesPerVoxel (one line with the sum).
// ReadOptions::sliceSubdivision resolved for a grid (auto: the largest factor up to the spacing ratio that
// keeps the voxels within maxBytes); *wanted: the factor before that cut.
int subdivisionFor(const glm::ivec3& dims, const glm::dvec3& spacing, const ReadOptions& o,
                   int* wanted = nullptr);
// spacing: for ReadOptions::sliceSubdivision (the subdivided voxels are counted); zero: not subdivided.
// readerBytes: what the read itself holds a voxel (int16 read straight: 2; through float: 6), counted
// when it is more than the run's options.bytesPerVoxel. held: the least a voxel costs (the int16 volume,
// 2; 0 for a volume read slab by slab, which only the run's cost counts).
void checkBudget(const glm::ivec3& dims, const glm::dvec3& spacing, const ReadOptions& options,
                 const std::string& source, double readerBytes = kFloatReadBytes, double held = 2.0);

std::string trim(const std::string& s);

// A DICOM Part 10 file ("DICM" at byte 128) that GDCM would abort on, or allocate what a damaged length
// claims for: the reason in words; "" for a sound one and for any file that is not Part 10. Every path
// that hands a file to GDCM asks this first.
std::string damagedPart10File(const std::string& file);
// A file without the Part 10 preamble, walked as the raw data set GDCM would read it: the element that
// claims more than the file holds, in words; "" for Part 10 files and raw data sets that read to the end.
std::string damagedRawDataSet(const std::string& file);

} // namespace lao::detail
