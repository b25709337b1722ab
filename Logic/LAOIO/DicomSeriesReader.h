#pragma once
// DICOM series discovery and loading through ITK (GDCMSeriesFileNames, ImageSeriesReader + GDCMImageIO).
// Slices are ordered by their position along the slice normal, d = dot(ImagePositionPatient, row x col),
// never by file name or InstanceNumber. Geometry (LPS, see VolumeIO.h): origin = IPP of the first sorted
// slice; direction columns = row direction IOP[0..2], column direction IOP[3..5], their cross product;
// spacing = (PixelSpacing[1], PixelSpacing[0], distance between slice positions).
#include "LAOIO/VolumeIO.h"

#include <cstddef>
#include <string>
#include <vector>

namespace lao {

struct DicomSeriesInfo {
  std::string uid, description, modality;
  std::size_t sliceCount = 0;
  int rows = 0, columns = 0;
  std::vector<std::string> files; // full paths, sorted along the slice normal
};

// Every series in folder (not recursive), largest first. Throws lao::Error for a missing or empty folder
// or one without DICOM files.
std::vector<DicomSeriesInfo> listDicomSeries(const std::string& folder);

// Loads one series as HU (rescale slope/intercept applied, rounded to int16). Refuses, with the offending
// positions and files, missing slices, non-uniform spacing, gantry tilt and non-orthonormal orientation
// unless options.resample is set; then the series is resampled onto a regular grid (see DicomResample).
LoadedVolume readDicomSeries(const std::string& folder, const ReadOptions& options = {});

} // namespace lao
