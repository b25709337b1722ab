#pragma once
// Volume files in and out of the engine (docs/ARCHITECTURE.md, "Data flow": Load). Every reader returns HU
// as int16 with ITK/DICOM geometry in LPS patient coordinates (mm): physical = origin + direction *
// (spacing .* index). 3D Slicer shows RAS = diag(-1,-1,1) * LPS; NRRD files written here say "space:
// left-posterior-superior", so Slicer converts on load. Nothing here writes next to an input unless the
// caller names that path.
#include "LAOCore/AttributeMap.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Settings.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeSource.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lao {

struct LoadedVolume {
  Volume volume;
  std::string source;                           // folder or file it came from
  std::string seriesUid, description, modality; // DICOM only (empty for ITK files)
  std::vector<std::string> warnings; // non-fatal findings (non-CT modality, resampling, ignored files)
  std::vector<std::string> notes;    // what was done to it on purpose (slice subdivision)
};

struct ReadOptions {
  std::string seriesUid; // empty: the CT series with most slices (any modality if there is no CT)
  bool resample =
      false; // resample tilted / non-uniform / gapped series onto a regular grid instead of refusing
  std::size_t maxBytes = std::size_t(4)
                         << 30; // refuse volumes whose voxels need more (checked on the header)
  // What a voxel costs the caller in all (the int16 volume alone: 2) and what that covers, for the message:
  // a command that will allocate light and passes sets its own figure, so it refuses before any of it.
  double bytesPerVoxel = 2.0;
  std::size_t fixedBytes = 0; // what the run takes beyond that whatever the volume (packed atlases)
  std::string cost = "as int16";
  std::string limitName = "ReadOptions::maxBytes";
  // readVolume: subdivide the slices (sliceSubdivision() in Volume.h: 0 auto, 1 off, 2-4) after reading;
  // the budget counts the subdivided voxels. Auto also stays within maxSubdividedVoxels (0: no cap).
  int sliceSubdivision = 1;
  std::size_t maxSubdividedVoxels = 0;
};

// The budget of a front end that shows the volume in a VTK view (the viewer, 3D Slicer), from the
// settings' memory limit and what it holds (BENCHMARKS.md, "The viewer's memory per voxel": lao-viewer's
// peak RSS on the 128^3 and 256^3 phantoms and with the 256^3 one's view on every 2nd voxel): per voxel of
// the volume, the CT and the pipeline (with full LOD its light and pass); per voxel of the view's grid, the
// published light, the render volume (HU and light, 4 x int16), its packed copies in flight and the OpenGL
// driver's copy of the texture; auto LOD adds the atlases. 3D Slicer's light volume node reads the pipeline's
// light in place, so the logic holds what the viewer holds. A view above the limit is drawn on every step-th
// voxel (viewStep, up to kMaxViewStep); the read refuses, from the header, only a volume whose view would not
// fit even then. `who` and `limitName` word the refusal; the slice subdivision is the settings'.
constexpr int kMaxViewStep = 4;
ReadOptions viewReadOptions(const Settings& s, const std::string& who, const std::string& limitName);
double viewBytes(const Geometry& g, const Settings& s,
                 int step);                         // all of it, the view on every step-th voxel
int viewStep(const Geometry& g, const Settings& s); // the finest that fits (kMaxViewStep at most)

// Folder -> DICOM series (readDicomSeries). A .dcm file -> the series it belongs to, from its folder.
// Any other file -> readVolumeFile. Then ReadOptions::sliceSubdivision (a warning says it happened).
LoadedVolume readVolume(const std::string& pathOrFolder, const ReadOptions& options = {});
// readVolume without the slice subdivision.
LoadedVolume readOriginalVolume(const std::string& pathOrFolder, const ReadOptions& options = {});
// Any ITK-readable 3D scalar image (.nrrd/.nhdr/.mha/.mhd/.nii/.nii.gz), spacing/origin/direction kept.
// int16 files are read straight into the volume; other types through float, rounded to int16 (values
// outside int16 are an error). 2D images are refused.
LoadedVolume readVolumeFile(const std::string& path, const ReadOptions& options = {});
// The run's budget check of readVolume (ReadOptions::maxBytes against bytesPerVoxel and fixedBytes) for a
// volume that is not read whole (a VolumeSource): the same one-line refusal, naming `what`.
void checkReadBudget(const Geometry& g, const ReadOptions& o, const std::string& what);
// The grid a volume file's header gives (as readVolumeFile reads it), without its voxels.
Geometry readVolumeGeometry(const std::string& path);
// The file read slab by slab with positioned reads (volumes beyond memory): int16 NRRD (.nrrd, .nhdr) raw,
// or gzip inflated once, in order, into an unnamed file in the temporary folder; MetaImage (.mha,
// .mhd), raw or compressed (zlib, inflated once as gzip NRRD); any byte order. Null, with the reason in
// *why, for any other file (another voxel type, NIfTI) or a gzip NRRD without room for its copy: readVolume
// reads those whole. No slice subdivision. A DICOM folder (or a .dcm file: its folder) streams slice by
// slice, one file at a time, when its stack is regular (no resampling); seriesUid picks the series as
// ReadOptions::seriesUid does, and the reader's warnings (other series, files left out, not CT) go to
// *warnings.
std::shared_ptr<const VolumeSource> openVolumeSource(const std::string& path, std::string* why,
                                                     const std::string& seriesUid = {},
                                                     std::vector<std::string>* warnings = nullptr);

// Writers are atomic: they write "<dir>/.<name>.tmp-<pid>.<ext>" and rename it onto path, removing the
// temporary on failure, so path is either the old file or the complete new one. Detached-header formats
// (.nhdr/.mhd) are refused because their data file could not be renamed with the header.
void writeVolume(const Volume& volume, const std::string& path); // .nrrd, .mha, .nii, .nii.gz; int16
// An int16 volume written slab by slab, never held whole: fill(z0, z1, out) puts slices [z0, z1) of grid g
// into out (x fastest), at most slabSlices at a time; uncompressed .nrrd (encoding raw) or .mha (one
// file), so readers can reach any slice by its offset. Atomic as writeVolume.
using VolumeSlabFill = std::function<void(int z0, int z1, std::int16_t* out)>;
void writeVolumeSlabs(const Geometry& g, int slabSlices, const VolumeSlabFill& fill, const std::string& path);
bool writesSlabs(const std::string& path); // whether writeVolumeSlabs takes the file's extension
// 3-component float vector image; .nrrd (Slicer loads it as a vector volume) or .mha.
// `keys` become NRRD key/value pairs ("key:=value") in the header.
void writeLightVolume(const LightVolume& light, const std::string& path, const AttributeMap& keys = {});
// The same .nrrd file written slab by slab, so the light on the whole grid is never held: fill(z0, z1, out)
// puts slices [z0, z1) of the grid g into out (x fastest), at most slabSlices at a time.
using LightSlabFill = std::function<void(int z0, int z1, glm::vec3* out)>;
void writeLightVolumeSlabs(const Geometry& g, int slabSlices, const LightSlabFill& fill,
                           const std::string& path, const AttributeMap& keys = {});
LightVolume readLightVolume(const std::string& path);
void writePng(const RGBImage& image, const std::string& path); // through ITK PNGImageIO
// Throws lao::Error (one line: the folder and why) unless a file can be created beside `path`: outputs are
// checked before any work, so a long compute does not end in "cannot write".
void checkWritable(const std::string& path);
RGBImage readPng(const std::string& path); // grey / RGBA PNGs become RGB

} // namespace lao
