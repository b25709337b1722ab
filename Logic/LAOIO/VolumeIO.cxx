// ITK file IO for volumes, light volumes and PNGs, the atomic-write helper and the float -> int16 rule
// shared with the DICOM reader.
#include "LAOIO/IOInternal.h"

#include "LAOCore/DisplayVolume.h"

#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkPNGImageIO.h>
#include <itkRGBPixel.h>
#include <itkVector.h>

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace lao {
namespace detail {

std::string trim(const std::string& s) {
  const auto keep = [](char c) { return c != ' ' && c != '\0' && c != '\t' && c != '\r' && c != '\n'; };
  const auto b = std::find_if(s.begin(), s.end(), keep);
  const auto e = std::find_if(s.rbegin(), s.rend(), keep).base();
  return b < e ? std::string(b, e) : std::string();
}

std::vector<std::int16_t> toInt16(const float* values, std::size_t count, const glm::ivec3& dims,
                                  const std::string& source) {
  std::vector<std::int16_t> out(count);
  for (std::size_t n = 0; n < count; ++n) {
    const double v = std::nearbyint(double(values[n]));
    if (!(v >= -32768.0 && v <= 32767.0)) {
      const std::size_t plane = std::size_t(dims.x) * dims.y;
      throw Error(cat(source, ": value ", values[n], " at voxel (", n % dims.x, ", ", (n % plane) / dims.x,
                      ", ", n / plane,
                      ") does not fit int16 [-32768, 32767] (after rescale slope/intercept)"));
    }
    out[n] = static_cast<std::int16_t>(v);
  }
  return out;
}

namespace {
double bytesFor(const glm::ivec3& d, int n, const ReadOptions& o) {
  return double(d.x) * d.y * ((d.z - 1.0) * n + 1.0) * std::max(2.0, o.bytesPerVoxel) + double(o.fixedBytes);
}
} // namespace

int subdivisionFor(const glm::ivec3& dims, const glm::dvec3& spacing, const ReadOptions& o, int* wanted) {
  Geometry g;
  g.dims = dims;
  g.spacing = spacing;
  int n = sliceSubdivision(g, o.sliceSubdivision);
  if (wanted) *wanted = n;
  // Auto takes the largest factor that fits the limit; a factor asked for is refused in checkBudget.
  auto over = [&](int f) {
    const double voxels = double(dims.x) * dims.y * ((dims.z - 1.0) * f + 1.0);
    return bytesFor(dims, f, o) > double(o.maxBytes) ||
           (o.maxSubdividedVoxels > 0 && voxels > double(o.maxSubdividedVoxels));
  };
  while (o.sliceSubdivision == 0 && n > 1 && over(n)) --n;
  return n;
}

void checkBudget(const glm::ivec3& dims, const glm::dvec3& spacing, const ReadOptions& o,
                 const std::string& source, double readerBytes, double held) {
  glm::ivec3 d = dims;
  if (spacing.x > 0.0) d.z = (dims.z - 1) * subdivisionFor(dims, spacing, o) + 1;
  const bool reading = readerBytes > o.bytesPerVoxel;
  const double voxels = double(d.x) * d.y * d.z,
               bytes = voxels * std::max({held, o.bytesPerVoxel, readerBytes}) + double(o.fixedBytes);
  auto mib = [](double b) { // whole MiB, or 3 significant digits below 10 MiB
    std::ostringstream t;
    if (b >= 10.0 * 1048576.0)
      t << std::lround(b / 1048576.0);
    else
      t << std::setprecision(3) << b / 1048576.0;
    return t.str();
  };
  if (bytes > double(o.maxBytes))
    throw Error(cat(source, ": ", d.x, " x ", d.y, " x ", d.z,
                    d != dims ? " voxels (slices subdivided)" : " voxels", " need about ", mib(bytes),
                    " MiB ",
                    reading ? cat("to be read (", readerBytes,
                                  " bytes a voxel: a float copy while converting to "
                                  "int16)")
                            : o.cost,
                    ", over the limit of ", mib(double(o.maxBytes)), " MiB (", o.limitName, ")"));
}

} // namespace detail

namespace {

using FloatVolume = itk::Image<float, 3>;
using ShortVolume = itk::Image<std::int16_t, 3>;
using VectorVolume = itk::Image<itk::Vector<float, 3>, 3>;
using RGBRaster = itk::Image<itk::RGBPixel<unsigned char>, 2>;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// The extension ITK dispatches on, keeping ".nii.gz" whole; case as in the name.
std::string extensionOf(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  if (name.size() > 7 && lower(name.substr(name.size() - 7)) == ".nii.gz")
    return name.substr(name.size() - 7);
  return fs::path(name).extension().string();
}

std::string tempPathFor(const std::string& path) {
  const fs::path p(path);
  const std::string name = p.filename().string();
  const std::string ext = extensionOf(path);
  const std::string stem = name.substr(0, name.size() - ext.size());
  return (p.parent_path() / cat(".", stem, ".tmp-", ::getpid(), ext)).string();
}

} // namespace

void checkWritable(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  const std::string tmp = tempPathFor(path);
  std::FILE* probe = std::fopen(tmp.c_str(), "wb");
  if (!probe)
    throw Error(cat("cannot write '", path, "': cannot create a file in folder '", dir.string(), "' (",
                    std::strerror(errno), ")"));
  std::fclose(probe);
  std::remove(tmp.c_str());
}

namespace {
// Writes through a temporary in the target folder (same extension, so ITK picks the same IO), then renames
// it onto path: readers never see a partial file and a failure leaves nothing behind.
template <typename WriteFn> void atomicWrite(const std::string& path, WriteFn&& write) {
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(cat("cannot write '", path, "': folder '", dir.string(), "' does not exist"));
  if (fs::is_directory(path, ec)) throw Error(cat("cannot write '", path, "': it is a folder"));
  checkWritable(path);
  const std::string tmp = tempPathFor(path);
  try {
    write(tmp);
  } catch (const itk::ExceptionObject& e) {
    std::remove(tmp.c_str());
    throw detail::readError(cat("writing '", path, "' failed"), e.GetDescription());
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw Error(cat("writing '", path, "' failed: ", e.what()));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error(
        cat("writing '", path, "' failed: cannot rename the temporary onto it: ", std::strerror(err)));
  }
}

itk::ImageIOBase::Pointer volumeIOForWrite(const std::string& path, bool allowNifti) {
  const std::string ext = lower(extensionOf(path));
  if (ext == ".nrrd") return itk::NrrdImageIO::New().GetPointer();
  if (ext == ".mha") return itk::MetaImageIO::New().GetPointer();
  if (allowNifti && (ext == ".nii" || ext == ".nii.gz")) return itk::NiftiImageIO::New().GetPointer();
  if (ext == ".nhdr" || ext == ".mhd")
    throw Error(cat("cannot write '", path, "': detached-header format ", ext,
                    " cannot be written atomically; use .nrrd or .mha"));
  throw Error(cat("cannot write '", path, "': extension '", ext, "' is not one of .nrrd, .mha",
                  allowNifti ? ", .nii, .nii.gz" : ""));
}

// Explicit IO objects rather than ITK's factory registry, so a static link cannot lose a format.
itk::ImageIOBase::Pointer ioForRead(const std::string& path) {
  // No PNG: a volume is never one, and ITK's PNG reader aborts the process on a damaged file.
  const std::vector<itk::ImageIOBase::Pointer> candidates = {
      itk::NrrdImageIO::New().GetPointer(), itk::MetaImageIO::New().GetPointer(),
      itk::NiftiImageIO::New().GetPointer(), itk::GDCMImageIO::New().GetPointer()};
  for (const auto& io : candidates) {
    // GDCM asserts on a damaged Part 10 file, ending the process (a fuzz finding).
    if (dynamic_cast<itk::GDCMImageIO*>(io.GetPointer()))
      if (const std::string why = detail::damagedPart10File(path); !why.empty())
        throw Error(cat("'", path, "' is a damaged DICOM file (", why, "), not a volume ITK can read"));
    if (io->CanReadFile(path.c_str())) return io;
  }
  throw Error(
      cat("'", path, "' is not a volume file ITK can read (.nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz, DICOM)"));
}

void checkReadable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(cat("'", path, "' does not exist"));
  if (fs::is_directory(path, ec)) throw Error(cat("'", path, "' is a folder, expected a file"));
}

// Reads header information and checks the voxel shape; returns the IO ready for an ImageFileReader.
itk::ImageIOBase::Pointer openImage(const std::string& path, unsigned components) {
  checkReadable(path);
  itk::ImageIOBase::Pointer io = ioForRead(path);
  io->SetFileName(path);
  try {
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw detail::readError(cat("cannot read '", path, "'"), e.GetDescription());
  }
  if (io->GetNumberOfComponents() != components)
    throw Error(cat("'", path, "' has ", io->GetNumberOfComponents(), " components per voxel, expected ",
                    components));
  if (io->GetNumberOfDimensions() < 2 || io->GetNumberOfDimensions() > 3)
    throw Error(cat("'", path, "' has ", io->GetNumberOfDimensions(), " dimensions, expected 3"));
  return io;
}

template <typename ImageT> typename ImageT::Pointer readImage(const std::string& path, itk::ImageIOBase* io) {
  auto reader = itk::ImageFileReader<ImageT>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw detail::readError(cat("cannot read '", path, "'"), e.GetDescription());
  }
  return reader->GetOutput();
}

template <typename ImageT> typename ImageT::Pointer makeItkImage(const Geometry& g) {
  auto image = ImageT::New();
  typename ImageT::SizeType size;
  typename ImageT::SpacingType spacing;
  typename ImageT::PointType origin;
  typename ImageT::DirectionType direction;
  for (unsigned r = 0; r < 3; ++r) {
    size[r] = static_cast<itk::SizeValueType>(g.dims[r]);
    spacing[r] = g.spacing[r];
    origin[r] = g.origin[r];
    for (unsigned c = 0; c < 3; ++c) direction(r, c) = g.direction[c][r]; // glm is column-major
  }
  image->SetRegions(size);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  return image;
}

Geometry geometryOf(const itk::ImageBase<3>* image) {
  Geometry g;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  for (unsigned r = 0; r < 3; ++r) {
    g.dims[r] = static_cast<int>(size[r]);
    g.spacing[r] = image->GetSpacing()[r];
    g.origin[r] = image->GetOrigin()[r];
    for (unsigned c = 0; c < 3; ++c) g.direction[c][r] = image->GetDirection()(r, c);
  }
  return g;
}

// The geometry a reader would give the image, from the header alone.
Geometry geometryOf(const itk::ImageIOBase& io, const glm::ivec3& dims) {
  Geometry g;
  g.dims = dims;
  for (unsigned c = 0; c < 3; ++c) {
    g.spacing[c] = io.GetSpacing(c);
    g.origin[c] = io.GetOrigin(c);
    const std::vector<double> axis = io.GetDirection(c);
    for (unsigned r = 0; r < 3; ++r) g.direction[c][r] = axis[r];
  }
  return g;
}

template <typename ImageT> void writeImage(ImageT* image, itk::ImageIOBase* io, const std::string& path) {
  atomicWrite(path, [&](const std::string& tmp) {
    auto writer = itk::ImageFileWriter<ImageT>::New();
    writer->SetInput(image);
    writer->SetImageIO(io);
    writer->SetFileName(tmp);
    writer->UseCompressionOn();
    writer->Update();
  });
}

void checkVoxelCount(const Geometry& g, std::size_t n, const char* what) {
  g.validate(what);
  if (n != g.voxelCount())
    throw Error(cat(what, ": ", n, " voxels for a ", g.dims.x, " x ", g.dims.y, " x ", g.dims.z, " grid"));
}

} // namespace

namespace {
// The voxel counts of an opened 3D scalar image (2D images and sizes past int refused).
glm::ivec3 dimsOf(const itk::ImageIOBase& io, const std::string& path) {
  glm::ivec3 dims(1);
  for (unsigned a = 0; a < io.GetNumberOfDimensions(); ++a) {
    // Checked before the cast: a wrapped size would slip past the memory check (fuzz finding: an axis of
    // 8888888888881 voxels made ITK allocate 10 GB).
    const std::size_t n = io.GetDimensions(a);
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw Error(cat("'", path, "': axis ", a, " has ", n, " voxels, expected at most ",
                      std::numeric_limits<int>::max()));
    dims[a] = static_cast<int>(n);
  }
  // Occlusion needs a neighbourhood in 3D: a single image has none.
  if (io.GetNumberOfDimensions() == 2)
    throw Error(cat("'", path, "' is a 2D image (", dims.x, " x ", dims.y,
                    " pixels): expected a 3D volume (a CT series or a 3D file)"));
  return dims;
}
} // namespace

namespace {
// Measured, see the header: per voxel of the volume, and per voxel of the view's grid (with the 2 B of
// its filtered HU when the step is above 1).
constexpr double kFullInputBytes = 34, kFullViewBytes = 36, kAutoInputBytes = 11, kAutoViewBytes = 47;
double inputBytes(const Settings& s) {
  return s.lodMode == LODMode::Auto ? kAutoInputBytes : kFullInputBytes;
}
double viewVoxelBytes(const Settings& s) {
  return s.lodMode == LODMode::Auto ? kAutoViewBytes : kFullViewBytes;
}
double atlasBytes(const Settings& s) {
  return s.lodMode == LODMode::Auto ? 1.4 * s.lodBudgetMB * 1048576.0 : 0.0;
}
} // namespace

double viewBytes(const Geometry& g, const Settings& s, int step) {
  return double(g.voxelCount()) * inputBytes(s) +
         double(displayGrid(g, step).voxelCount()) * viewVoxelBytes(s) + atlasBytes(s);
}

int viewStep(const Geometry& g, const Settings& s) {
  int step = 1;
  while (step < kMaxViewStep && viewBytes(g, s, step) > double(s.memoryLimitBytes())) ++step;
  return step;
}

ReadOptions viewReadOptions(const Settings& s, const std::string& who, const std::string& limitName) {
  ReadOptions o;
  const bool packed = s.lodMode == LODMode::Auto;
  const double coarsest = 1.0 / (kMaxViewStep * kMaxViewStep * kMaxViewStep);
  o.maxBytes = s.memoryLimitBytes();
  o.bytesPerVoxel =
      inputBytes(s) + viewVoxelBytes(s) * coarsest; // refused only when the coarsest view is over
  o.fixedBytes = static_cast<std::size_t>(atlasBytes(s));
  o.cost = cat("for ", who, " with ", packed ? "auto" : "full", " LOD and its view on every ", kMaxViewStep,
               "th voxel (about ", o.bytesPerVoxel, " bytes a voxel",
               packed ? cat(" + ", std::lround(o.fixedBytes / 1048576.0), " MiB of atlases") : "", ")");
  o.limitName = limitName;
  o.sliceSubdivision = s.sliceSubdivision;
  return o;
}

void checkReadBudget(const Geometry& g, const ReadOptions& o, const std::string& what) {
  detail::checkBudget(g.dims, g.spacing, o, what, 0.0, 0.0); // nothing held whole: the run's cost alone
}

Geometry readVolumeGeometry(const std::string& path) {
  itk::ImageIOBase::Pointer io = openImage(path, 1);
  Geometry g = geometryOf(*io, dimsOf(*io, path));
  g.validate(path.c_str());
  return g;
}

LoadedVolume readVolumeFile(const std::string& path, const ReadOptions& options) {
  itk::ImageIOBase::Pointer io = openImage(path, 1);
  const glm::ivec3 dims = dimsOf(*io, path);
  glm::dvec3 spacing(1.0);
  for (unsigned a = 0; a < io->GetNumberOfDimensions() && a < 3; ++a) spacing[a] = io->GetSpacing(a);
  const bool int16 = io->GetComponentType() == itk::IOComponentEnum::SHORT;
  detail::checkBudget(dims, spacing, options, cat("'", path, "'"), int16 ? 2.0 : detail::kFloatReadBytes);
  LoadedVolume out;
  out.source = path;
  if (int16) {
    // int16 on disk (a CT's usual type; NIfTI with a rescale slope reports float): read straight into the
    // volume, 2 B a voxel instead of the float copy's 6.
    out.volume.geometry = geometryOf(*io, dims);
    out.volume.geometry.validate(path.c_str());
    assignLarge(out.volume.voxels, out.volume.geometry.voxelCount(), std::int16_t(0));
    itk::ImageIORegion region(3);
    for (unsigned a = 0; a < 3; ++a) region.SetSize(a, static_cast<itk::SizeValueType>(dims[a]));
    io->SetIORegion(region);
    try {
      io->Read(out.volume.voxels.data());
    } catch (const itk::ExceptionObject& e) {
      throw detail::readError(cat("cannot read '", path, "'"), e.GetDescription());
    }
    return out;
  }
  FloatVolume::Pointer image = readImage<FloatVolume>(path, io);
  out.volume.geometry = geometryOf(image);
  out.volume.geometry.validate(path.c_str());
  out.volume.voxels =
      detail::toInt16(image->GetBufferPointer(), out.volume.geometry.voxelCount(), dims, cat("'", path, "'"));
  return out;
}

namespace {
LoadedVolume subdivided(LoadedVolume v, const ReadOptions& o) {
  int wanted = 1;
  const int n = detail::subdivisionFor(v.volume.geometry.dims, v.volume.geometry.spacing, o, &wanted);
  if (n < wanted)
    v.notes.push_back(cat("slices subdivided ", n, "x, not ", wanted, "x: that would need more than the ",
                          o.maxBytes / 1048576, " MiB of ", o.limitName,
                          o.maxSubdividedVoxels ? cat(" or ", o.maxSubdividedVoxels, " voxels") : ""));
  if (n == 1) return v;
  const double from = v.volume.geometry.spacing.z;
  v.volume = subdivideSlices(v.volume, n);
  v.notes.push_back(cat("slices subdivided ", n, "x for the LAO light (", from, " -> ",
                        v.volume.geometry.spacing.z, " mm; --slice-subdivision 1 keeps them)"));
  return v;
}
} // namespace

LoadedVolume readVolume(const std::string& pathOrFolder, const ReadOptions& options) {
  return subdivided(readOriginalVolume(pathOrFolder, options), options);
}

LoadedVolume readOriginalVolume(const std::string& pathOrFolder, const ReadOptions& options) {
  std::error_code ec;
  if (!fs::exists(pathOrFolder, ec)) throw Error(cat("'", pathOrFolder, "' does not exist"));
  if (fs::is_directory(pathOrFolder, ec)) return readDicomSeries(pathOrFolder, options);
  const std::string ext = lower(extensionOf(pathOrFolder));
  auto gdcm = itk::GDCMImageIO::New();
  if (ext.empty() || ext == ".dcm" || ext == ".dicom") // GDCM reads these next: it asserts on damage
    if (const std::string why = detail::damagedPart10File(pathOrFolder); !why.empty())
      throw Error(cat("'", pathOrFolder, "' is a damaged DICOM file (", why, ")"));
  if (ext == ".dcm" || ext == ".dicom" || (ext.empty() && gdcm->CanReadFile(pathOrFolder.c_str()))) {
    // A single DICOM file stands for its series, read from the folder it lies in.
    ReadOptions o = options;
    if (o.seriesUid.empty()) {
      gdcm->SetFileName(pathOrFolder);
      try {
        gdcm->ReadImageInformation();
      } catch (const itk::ExceptionObject& e) {
        throw detail::readError(cat("cannot read DICOM file '", pathOrFolder, "'"), e.GetDescription());
      }
      std::string uid;
      gdcm->GetValueFromTag("0020|000e", uid);
      o.seriesUid = detail::trim(uid);
      if (o.seriesUid.empty())
        throw Error(cat("DICOM file '", pathOrFolder, "' has no SeriesInstanceUID (0020,000e)"));
    }
    const fs::path parent = fs::path(pathOrFolder).parent_path();
    return readDicomSeries(parent.empty() ? "." : parent.string(), o);
  }
  return readVolumeFile(pathOrFolder, options);
}

void writeVolume(const Volume& volume, const std::string& path) {
  checkVoxelCount(volume.geometry, volume.voxels.size(), "writeVolume");
  itk::ImageIOBase::Pointer io = volumeIOForWrite(path, true);
  auto image = makeItkImage<ShortVolume>(volume.geometry);
  // Borrow the voxels (ITK will not free or modify them); the writer only reads.
  image->GetPixelContainer()->SetImportPointer(const_cast<std::int16_t*>(volume.voxels.data()),
                                               volume.voxels.size(), false);
  writeImage(image.GetPointer(), io, path);
}

namespace {
// A NRRD header as ITK's NrrdImageIO writes it for a 3-vector float image (readers see no difference).
std::string lightNrrdHeader(const Geometry& g, const AttributeMap& keys) {
  std::ostringstream h;
  h << std::setprecision(17);
  h << "NRRD0004\n# Complete NRRD file format specification at:\n"
    << "# http://teem.sourceforge.net/nrrd/format.html\ntype: float\ndimension: 4\n"
    << "space: left-posterior-superior\nsizes: 3 " << g.dims.x << " " << g.dims.y << " " << g.dims.z
    << "\nspace directions: none";
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 d = g.direction[a] * g.spacing[a];
    h << " (" << d.x << "," << d.y << "," << d.z << ")";
  }
  h << "\nkinds: vector domain domain domain\nendian: little\nencoding: gzip\nspace origin: (" << g.origin.x
    << "," << g.origin.y << "," << g.origin.z << ")\n";
  for (const auto& [key, value] : keys) h << key << ":=" << value << "\n";
  h << "\n";
  return h.str();
}

// gzip (zlib, fastest level: the light is smooth and mostly 1.0, and a large grid is gigabytes) of the
// slabs, appended to the header.
void writeGzipSlabs(const std::string& file, const std::string& header, const Geometry& g, int slabSlices,
                    const LightSlabFill& fill) {
  std::ofstream out(file, std::ios::binary);
  out << header;
  z_stream z{};
  if (deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("zlib: cannot start a gzip stream");
  const std::size_t plane = static_cast<std::size_t>(g.dims.x) * g.dims.y;
  std::vector<glm::vec3> slab(plane * static_cast<std::size_t>(std::min(slabSlices, g.dims.z)));
  std::vector<unsigned char> buffer(1 << 20);
  auto pump = [&](int flush) {
    do {
      z.next_out = buffer.data();
      z.avail_out = static_cast<uInt>(buffer.size());
      deflate(&z, flush);
      out.write(reinterpret_cast<const char*>(buffer.data()), buffer.size() - z.avail_out);
    } while (z.avail_out == 0);
  };
  static_assert(sizeof(glm::vec3) == 12, "x, y, z floats back to back: the NRRD's 3-vector");
  for (int z0 = 0; z0 < g.dims.z && out; z0 += slabSlices) {
    const int z1 = std::min(g.dims.z, z0 + slabSlices);
    fill(z0, z1, slab.data());
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(slab.data());
    for (std::size_t left = plane * (z1 - z0) * sizeof(glm::vec3); left > 0;) { // uInt-sized pieces
      const std::size_t n = std::min<std::size_t>(left, 1u << 30);
      z.next_in = const_cast<unsigned char*>(bytes);
      z.avail_in = static_cast<uInt>(n);
      pump(Z_NO_FLUSH);
      bytes += n;
      left -= n;
    }
  }
  pump(Z_FINISH);
  deflateEnd(&z);
  if (!out.flush()) throw Error(cat("cannot write '", file, "': ", std::strerror(errno)));
}
} // namespace

void writeLightVolumeSlabs(const Geometry& g, int slabSlices, const LightSlabFill& fill,
                           const std::string& path, const AttributeMap& keys) {
  g.validate("writeLightVolumeSlabs");
  if (lower(extensionOf(path)) != ".nrrd")
    throw Error(cat("cannot write '", path, "' slab by slab: expected a .nrrd file"));
  if (slabSlices < 1) throw Error(cat("writeLightVolumeSlabs: slabs of ", slabSlices, " slices"));
  atomicWrite(path, [&](const std::string& tmp) {
    writeGzipSlabs(tmp, lightNrrdHeader(g, keys), g, slabSlices, fill);
  });
}

namespace {
// The raw int16 headers as ITK's NrrdImageIO and MetaImageIO read them (LPS; MetaImage's TransformMatrix
// lists each axis's direction in turn, as ITK writes it).
std::string rawVolumeHeader(const Geometry& g, bool nrrd) {
  std::ostringstream h;
  h << std::setprecision(17);
  if (nrrd) {
    h << "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: " << g.dims.x << " "
      << g.dims.y << " " << g.dims.z << "\nspace directions:";
    for (int a = 0; a < 3; ++a) {
      const glm::dvec3 d = g.direction[a] * g.spacing[a];
      h << " (" << d.x << "," << d.y << "," << d.z << ")";
    }
    h << "\nkinds: domain domain domain\nendian: little\nencoding: raw\nspace origin: (" << g.origin.x << ","
      << g.origin.y << "," << g.origin.z << ")\n\n";
    return h.str();
  }
  h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
    << "CompressedData = False\nTransformMatrix =";
  for (int a = 0; a < 3; ++a)
    h << " " << g.direction[a].x << " " << g.direction[a].y << " " << g.direction[a].z;
  h << "\nOffset = " << g.origin.x << " " << g.origin.y << " " << g.origin.z
    << "\nCenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\nElementSpacing = " << g.spacing.x << " "
    << g.spacing.y << " " << g.spacing.z << "\nDimSize = " << g.dims.x << " " << g.dims.y << " " << g.dims.z
    << "\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
  return h.str();
}
} // namespace

bool writesSlabs(const std::string& path) {
  const std::string e = lower(extensionOf(path));
  return e == ".nrrd" || e == ".mha";
}

void writeVolumeSlabs(const Geometry& g, int slabSlices, const VolumeSlabFill& fill,
                      const std::string& path) {
  g.validate("writeVolumeSlabs");
  if (!writesSlabs(path))
    throw Error(cat("cannot write '", path, "' slab by slab: expected a .nrrd or .mha file"));
  if (slabSlices < 1) throw Error(cat("writeVolumeSlabs: slabs of ", slabSlices, " slices"));
  static_assert(sizeof(std::int16_t) == 2, "int16 little-endian on every supported machine");
  atomicWrite(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << rawVolumeHeader(g, lower(extensionOf(path)) == ".nrrd");
    const std::size_t plane = static_cast<std::size_t>(g.dims.x) * g.dims.y;
    std::vector<std::int16_t> slab(plane * static_cast<std::size_t>(std::min(slabSlices, g.dims.z)));
    for (int z0 = 0; z0 < g.dims.z && out; z0 += slabSlices) {
      const int z1 = std::min(g.dims.z, z0 + slabSlices);
      fill(z0, z1, slab.data());
      out.write(reinterpret_cast<const char*>(slab.data()),
                static_cast<std::streamsize>(plane * (z1 - z0) * sizeof(std::int16_t)));
    }
    if (!out.flush()) throw Error(cat("cannot write '", tmp, "': ", std::strerror(errno)));
  });
}

void writeLightVolume(const LightVolume& light, const std::string& path, const AttributeMap& keys) {
  checkVoxelCount(light.geometry, light.voxels.size(), "writeLightVolume");
  if (lower(extensionOf(path)) == ".nrrd") { // one NRRD writer for whole volumes and slabs
    const std::size_t plane = static_cast<std::size_t>(light.dims().x) * light.dims().y;
    writeLightVolumeSlabs(
        light.geometry, 64,
        [&](int z0, int z1, glm::vec3* out) {
          std::copy(light.voxels.begin() + plane * z0, light.voxels.begin() + plane * z1, out);
        },
        path, keys);
    return;
  }
  itk::ImageIOBase::Pointer io = volumeIOForWrite(path, false);
  auto image = makeItkImage<VectorVolume>(light.geometry);
  image->Allocate();
  for (const auto& [key, value] : keys) // NrrdImageIO writes string entries as "key:=value"
    itk::EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), key, value);
  itk::Vector<float, 3>* dst = image->GetBufferPointer();
  for (std::size_t n = 0; n < light.voxels.size(); ++n)
    for (unsigned c = 0; c < 3; ++c) dst[n][c] = light.voxels[n][c];
  writeImage(image.GetPointer(), io, path);
}

LightVolume readLightVolume(const std::string& path) {
  itk::ImageIOBase::Pointer io = openImage(path, 3);
  VectorVolume::Pointer image = readImage<VectorVolume>(path, io);
  LightVolume out(geometryOf(image));
  out.geometry.validate(path.c_str());
  const itk::Vector<float, 3>* src = image->GetBufferPointer();
  for (std::size_t n = 0; n < out.voxels.size(); ++n)
    out.voxels[n] = glm::vec3(src[n][0], src[n][1], src[n][2]);
  return out;
}

void writePng(const RGBImage& rgb, const std::string& path) {
  if (rgb.width <= 0 || rgb.height <= 0 || rgb.rgb.size() != std::size_t(rgb.width) * rgb.height * 3)
    throw Error(cat("writePng '", path, "': image is ", rgb.width, " x ", rgb.height, " with ",
                    rgb.rgb.size(), " bytes, expected a non-empty image with 3 bytes per pixel"));
  if (lower(extensionOf(path)) != ".png")
    throw Error(cat("writePng '", path, "': expected a .png file name"));
  auto image = RGBRaster::New();
  RGBRaster::SizeType size;
  size[0] = static_cast<itk::SizeValueType>(rgb.width);
  size[1] = static_cast<itk::SizeValueType>(rgb.height);
  image->SetRegions(size);
  image->Allocate();
  std::memcpy(image->GetBufferPointer(), rgb.rgb.data(), rgb.rgb.size()); // RGBPixel<uchar> is 3 packed bytes
  auto io = itk::PNGImageIO::New();
  atomicWrite(path, [&](const std::string& tmp) {
    auto writer = itk::ImageFileWriter<RGBRaster>::New();
    writer->SetInput(image);
    writer->SetImageIO(io);
    writer->SetFileName(tmp);
    writer->Update();
  });
}

namespace {
// libpng, through ITK's PNG reader, aborts the process on a damaged chunk: the chunk structure is walked
// first (signature, then length, a type of 4 letters and a CRC that fit in the file, up to IEND).
std::string damagedPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  unsigned char b[8];
  in.seekg(0);
  if (size < 8 || !in.read(reinterpret_cast<char*>(b), 8) || std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) != 0)
    return "no PNG signature";
  for (std::streamoff at = 8;;) {
    if (at + 8 > size) return cat("it ends at byte ", size, " before its IEND chunk");
    in.seekg(at);
    in.read(reinterpret_cast<char*>(b), 8);
    const std::streamoff length = (std::streamoff(b[0]) << 24) | (b[1] << 16) | (b[2] << 8) | b[3];
    for (int i = 4; i < 8; ++i)
      if (!std::isalpha(b[i])) return cat("the chunk at byte ", at, " has no valid type");
    if (at + 12 + length > size) return cat("the chunk at byte ", at, " runs past its end");
    if (std::memcmp(b + 4, "IEND", 4) == 0) return {};
    at += 12 + length;
  }
}
} // namespace

RGBImage readPng(const std::string& path) {
  checkReadable(path);
  auto io = itk::PNGImageIO::New();
  if (!io->CanReadFile(path.c_str())) throw Error(cat("'", path, "' is not a PNG file"));
  if (const std::string why = damagedPng(path); !why.empty())
    throw Error(cat("'", path, "' is a damaged PNG file (", why, ")"));
  auto reader = itk::ImageFileReader<RGBRaster>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw detail::readError(cat("cannot read '", path, "'"), e.GetDescription());
  }
  const auto size = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
  RGBImage out(static_cast<int>(size[0]), static_cast<int>(size[1]));
  std::memcpy(out.rgb.data(), reader->GetOutput()->GetBufferPointer(), out.rgb.size());
  return out;
}

} // namespace lao
