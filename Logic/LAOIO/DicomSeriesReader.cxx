// Picks a series, reads its pixels in sorted order with ITK's ImageSeriesReader + GDCMImageIO (which applies
// RescaleSlope/Intercept, so the float output is HU) and turns them into a lao::Volume.
#include "LAOIO/IOInternal.h"

#include <gdcmAttribute.h>
#include <gdcmReader.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageSeriesReader.h>

#include <algorithm>
#include <filesystem>
#include <set>

namespace lao {
namespace {

using FloatVolume = itk::Image<float, 3>;

std::string describe(const detail::SeriesScan& s) {
  return cat(s.info.uid, " (", s.info.modality.empty() ? "no modality" : s.info.modality, ", ",
             s.info.sliceCount, " slices",
             s.info.description.empty() ? "" : ", \"" + s.info.description + "\"", ")");
}

const detail::SeriesScan& chooseSeries(const std::vector<detail::SeriesScan>& scans, const std::string& uid,
                                       const std::string& folder) {
  if (!uid.empty()) {
    const std::string wanted = detail::trim(uid);
    for (const auto& s : scans)
      if (s.info.uid == wanted) return s;
    std::string available;
    for (const auto& s : scans) available += (available.empty() ? "" : "; ") + describe(s);
    throw Error(
        cat("series UID '", wanted, "' is not in DICOM folder '", folder, "'; available: ", available));
  }
  // scans are sorted by slice count, so the first CT one is the largest CT series.
  for (const auto& s : scans)
    if (s.info.modality == "CT") return s;
  return scans.front();
}

// One file's pixels as the series reader reads them (GDCMImageIO, rescale applied); null with the
// library's cause in *why (and its full text in *details) when it cannot be read.
itk::Image<float, 2>::Pointer readSlice(const std::string& f, std::string* why,
                                        std::string* details = nullptr) {
  auto reader = itk::ImageFileReader<itk::Image<float, 2>>::New();
  reader->SetImageIO(itk::GDCMImageIO::New());
  reader->SetFileName(f);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    *why = detail::libraryCause(e.GetDescription());
    if (details) *details = e.GetDescription();
    return nullptr;
  }
  return reader->GetOutput();
}

// ImageSeriesReader's exception does not always say which slice failed; find it by reading each alone.
std::string findUnreadable(const std::vector<std::string>& files) {
  std::string why;
  for (const std::string& f : files)
    if (!readSlice(f, &why)) return cat("'", f, "': ", why);
  return {};
}

// GDCM accepts truncated pixel data ("Incomplete Pixel Data found") and ITK then returns zeros, so check
// that each uncompressed file really holds rows * columns * samples * bitsAllocated/8 bytes of pixels.
void checkPixelData(const detail::SeriesScan& s) {
  const gdcm::Tag pixelData(0x7fe0, 0x0010);
  for (const std::string& f : s.info.files) {
    gdcm::Reader reader;
    reader.SetFileName(f.c_str());
    // Skipping the pixel value leaves the stream where it starts.
    if (!reader.ReadUpToTag(pixelData, std::set<gdcm::Tag>{pixelData}))
      throw Error(cat("DICOM series ", s.info.uid, ": cannot parse the header of '", f, "'"));
    if (reader.GetFile().GetHeader().GetDataSetTransferSyntax().IsEncapsulated()) continue;
    const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
    gdcm::Attribute<0x0028, 0x0100> bits{16};
    gdcm::Attribute<0x0028, 0x0002> samples{1};
    if (ds.FindDataElement(bits.GetTag())) bits.Set(ds);
    if (ds.FindDataElement(samples.GetTag())) samples.Set(ds);
    const std::uintmax_t need =
        std::uintmax_t(s.info.rows) * s.info.columns * samples.GetValue() * ((bits.GetValue() + 7) / 8);
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(f, ec);
    const std::uintmax_t at = reader.GetStreamCurrentPosition();
    if (ec || size < at || size - at < need)
      throw Error(cat("DICOM series ", s.info.uid, ": '", f,
                      "' is truncated or corrupt: its pixel data needs ", need, " bytes but only ",
                      ec || size < at ? 0 : size - at, " remain (file size ", size, " bytes)"));
  }
}

// Reads all slices in the given order; the result holds rows*columns floats per slice.
FloatVolume::Pointer readStack(const detail::SeriesScan& s) {
  auto reader = itk::ImageSeriesReader<FloatVolume>::New();
  reader->SetImageIO(itk::GDCMImageIO::New());
  reader->SetFileNames(s.info.files);
  reader->MetaDataDictionaryArrayUpdateOff();
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    const std::string bad = findUnreadable(s.info.files);
    throw Error(cat("reading DICOM series ", s.info.uid, " in '", s.folder, "' failed: ",
                    bad.empty() ? detail::libraryCause(e.GetDescription()) : "cannot read " + bad),
                e.GetDescription());
  }
  FloatVolume::Pointer image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  if (int(size[0]) != s.info.columns || int(size[1]) != s.info.rows || size[2] != s.info.sliceCount)
    throw Error(cat("DICOM series ", s.info.uid, " in '", s.folder, "': pixel data is ", size[0], " x ",
                    size[1], " x ", size[2], " but the headers describe ", s.info.columns, " x ", s.info.rows,
                    " x ", s.info.sliceCount, " (multi-frame files are not supported)"));
  return image;
}

// What a user is told about the series chosen: others in the folder, files left out, a modality not CT.
std::vector<std::string> seriesWarnings(const std::vector<detail::SeriesScan>& scans,
                                        const detail::SeriesScan& s, const std::string& folder) {
  std::vector<std::string> w;
  if (scans.size() > 1)
    w.push_back(cat("folder '", folder, "' holds ", scans.size(), " series; loaded ", describe(s),
                    " (choose another with ReadOptions::seriesUid)"));
  if (!s.ignoredFiles.empty())
    w.push_back(cat(s.ignoredFiles.size(), " file(s) in '", folder,
                    "' are not readable DICOM and were ignored, e.g. '",
                    std::filesystem::path(s.ignoredFiles.front()).filename().string(), "'"));
  if (s.info.modality != "CT")
    w.push_back(cat("series ", s.info.uid, " has modality '", s.info.modality,
                    "', not CT: its values are used as if they were HU"));
  return w;
}

// A regular stack read one file (slice) at a time: the pixels each slice's ImageFileReader gives, as the
// series reader gives them (same ImageIO, same rescale), rounded as readDicomSeries rounds them.
class DicomSliceSource final : public VolumeSource {
public:
  DicomSliceSource(detail::SeriesScan s, const Geometry& g, std::string source)
      : scan_(std::move(s)), geometry_(g), source_(std::move(source)) {}
  const Geometry& geometry() const override { return geometry_; }
  std::string describe() const override { return source_; }
  void readSlices(int z0, int z1, std::int16_t* out) const override {
    const detail::QuietLibraries quiet;
    const glm::ivec3 plane(geometry_.dims.x, geometry_.dims.y, 1);
    const std::size_t n = std::size_t(plane.x) * plane.y;
    for (int k = z0; k < z1; ++k) {
      const std::string& f = scan_.info.files[k];
      std::string why, details;
      const itk::Image<float, 2>::Pointer slice = readSlice(f, &why, &details);
      if (!slice) throw Error(cat(source_, ": cannot read '", f, "': ", why), details);
      const auto size = slice->GetLargestPossibleRegion().GetSize();
      if (int(size[0]) != plane.x || int(size[1]) != plane.y)
        throw Error(cat(source_, ": '", f, "' holds ", size[0], " x ", size[1], " pixels, the series ",
                        plane.x, " x ", plane.y));
      const std::vector<std::int16_t> hu =
          detail::toInt16(slice->GetBufferPointer(), n, plane, cat(source_, ", slice ", k));
      std::copy(hu.begin(), hu.end(), out + std::size_t(k - z0) * n);
    }
  }

private:
  detail::SeriesScan scan_;
  Geometry geometry_;
  std::string source_;
};

} // namespace

std::shared_ptr<const VolumeSource> detail::openDicomSource(const std::string& folder,
                                                            const std::string& seriesUid, std::string* why,
                                                            std::vector<std::string>* warnings) {
  const detail::QuietLibraries quiet;
  const std::vector<detail::SeriesScan> scans = detail::scanDicomFolder(folder);
  const detail::SeriesScan& s = chooseSeries(scans, seriesUid, folder);
  const detail::SeriesLayout layout = detail::planSeriesLayout(s, true);
  if (layout.resample) {
    *why = cat("its slices need resampling (", layout.resampleReason, ")");
    return nullptr;
  }
  checkPixelData(s);
  if (warnings) *warnings = seriesWarnings(scans, s, folder);
  return std::make_shared<DicomSliceSource>(s, layout.geometry,
                                            cat("DICOM series ", s.info.uid, " in '", folder, "'"));
}

LoadedVolume readDicomSeries(const std::string& folder, const ReadOptions& options) {
  const detail::QuietLibraries quiet; // GDCM's own traces; the errors below say what is wrong
  const std::vector<detail::SeriesScan> scans = detail::scanDicomFolder(folder);
  const detail::SeriesScan& s = chooseSeries(scans, options.seriesUid, folder);

  LoadedVolume out;
  out.source = folder;
  out.seriesUid = s.info.uid;
  out.description = s.info.description;
  out.modality = s.info.modality;
  out.warnings = seriesWarnings(scans, s, folder);

  const detail::SeriesLayout layout = detail::planSeriesLayout(s, options.resample);
  const std::string source = cat("DICOM series ", s.info.uid, " in '", folder, "'");
  detail::checkBudget(layout.geometry.dims, layout.geometry.spacing, options, source);
  if (layout.resample) // the input stack is held as well while resampling
    detail::checkBudget({s.info.columns, s.info.rows, int(s.info.sliceCount)}, glm::dvec3(0.0), options,
                        source);

  checkPixelData(s);
  FloatVolume::Pointer stack = readStack(s);
  const float* pixels = stack->GetBufferPointer();
  out.volume.geometry = layout.geometry;
  if (layout.resample) {
    const std::size_t n = s.info.sliceCount * std::size_t(s.info.rows) * s.info.columns;
    const float background = *std::min_element(pixels, pixels + n);
    const std::vector<float> grid = detail::resampleSlices(pixels, s, layout.geometry, background);
    stack = nullptr; // release the input before converting
    out.volume.voxels = detail::toInt16(grid.data(), grid.size(), layout.geometry.dims, source);
    const glm::dvec3& sp = layout.geometry.spacing;
    out.warnings.push_back(cat("series ", s.info.uid, " was resampled onto a regular ",
                               layout.geometry.dims.x, " x ", layout.geometry.dims.y, " x ",
                               layout.geometry.dims.z, " grid (spacing ", sp.x, " x ", sp.y, " x ", sp.z,
                               " mm) because of ", layout.resampleReason));
  } else {
    out.volume.voxels = detail::toInt16(pixels, layout.geometry.voxelCount(), layout.geometry.dims, source);
  }
  return out;
}

} // namespace lao
