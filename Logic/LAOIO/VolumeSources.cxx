// Volume files read slab by slab (LAOCore/VolumeSource.h): raw int16 NRRD (.nrrd, .nhdr) and MetaImage
// (.mha, .mhd). ITK reads the header's geometry (the same as readVolumeFile's); the data's place, type,
// encoding and byte order come from the header's own fields, and slices are read with positioned reads.
#include "IOInternal.h"
#include "LAOCore/Error.h"
#include "LAOIO/VolumeIO.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace lao {
namespace {

class RawFileSource final : public VolumeSource {
public:
  RawFileSource(Geometry g, std::string file, std::uint64_t offset, bool bigEndian, std::string source)
      : g_(g), file_(std::move(file)), offset_(offset), swap_(bigEndian), source_(std::move(source)) {
    fd_ = ::open(file_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw Error(cat("cannot open '", file_, "': ", std::strerror(errno)));
  }
  ~RawFileSource() override { ::close(fd_); }
  const Geometry& geometry() const override { return g_; }
  std::string describe() const override { return source_; }
  void readSlices(int z0, int z1, std::int16_t* out) const override {
    if (z0 < 0 || z1 > g_.dims.z || z0 > z1)
      throw Error(cat("'", source_, "': slices [", z0, ", ", z1, ") of ", g_.dims.z));
    const std::uint64_t plane = static_cast<std::uint64_t>(g_.dims.x) * g_.dims.y * 2;
    char* to = reinterpret_cast<char*>(out);
    std::uint64_t at = offset_ + plane * static_cast<std::uint64_t>(z0), left = plane * (z1 - z0);
    while (left > 0) {
      const ssize_t n = ::pread(fd_, to, std::min<std::uint64_t>(left, 1u << 30), static_cast<off_t>(at));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw Error(cat("cannot read '", file_, "' at byte ", at, ": ",
                        n == 0 ? "the file ends there" : std::strerror(errno)));
      to += n, at += static_cast<std::uint64_t>(n), left -= static_cast<std::uint64_t>(n);
    }
    if (swap_)
      for (std::int16_t* p = out; p < reinterpret_cast<std::int16_t*>(to); ++p) {
        const auto u = static_cast<std::uint16_t>(*p);
        *p = static_cast<std::int16_t>(static_cast<std::uint16_t>(u << 8 | u >> 8));
      }
  }

private:
  Geometry g_;
  std::string file_;
  std::uint64_t offset_;
  bool swap_;
  std::string source_;
  int fd_ = -1;
};

std::string lowerCase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// Where the voxels are and how they are stored, from the header's own fields (empty why: streamable).
struct DataPlace {
  std::string file, why;
  std::uint64_t offset = 0;
  bool bigEndian = false;
};

DataPlace nrrdPlace(const std::string& path) {
  DataPlace d;
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::string> f;
  std::string line;
  std::getline(in, line); // NRRD000N
  while (std::getline(in, line) && !trimmed(line).empty()) {
    if (line[0] == '#' || line.find(":=") != std::string::npos) continue; // comments, key/value pairs
    const auto colon = line.find(':');
    if (colon != std::string::npos)
      f[lowerCase(trimmed(line.substr(0, colon)))] = trimmed(line.substr(colon + 1));
  }
  const std::string type = lowerCase(f["type"]), encoding = lowerCase(f["encoding"]);
  const std::string data = !f["data file"].empty() ? f["data file"] : f["datafile"];
  const std::string skip = !f["byte skip"].empty() ? f["byte skip"] : f["byteskip"];
  const std::string lines = !f["line skip"].empty() ? f["line skip"] : f["lineskip"];
  if (type != "short" && type != "int16" && type != "int16_t" && type != "signed short" &&
      type != "short int" && type != "signed short int")
    d.why = cat("voxel type '", type, "' (int16 streams)");
  else if (encoding != "raw")
    d.why = cat("encoding '", encoding, "' (raw streams)");
  else if ((!skip.empty() && skip != "0") || (!lines.empty() && lines != "0"))
    d.why = "a byte or line skip";
  else if (data.find(' ') != std::string::npos || data == "LIST")
    d.why = "a list of data files";
  if (!d.why.empty()) return d;
  d.bigEndian = lowerCase(f["endian"]) == "big";
  if (data.empty()) {
    d.file = path;
    d.offset = static_cast<std::uint64_t>(in.tellg());
  } else {
    d.file = fs::path(data).is_absolute() ? data : (fs::path(path).parent_path() / data).string();
  }
  return d;
}

DataPlace metaPlace(const std::string& path, std::uint64_t dataBytes) {
  DataPlace d;
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::string> f;
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = lowerCase(trimmed(line.substr(0, eq)));
    f[key] = trimmed(line.substr(eq + 1));
    if (key == "elementdatafile") break; // the last field; LOCAL data follows it
  }
  const std::string compressed = lowerCase(f["compresseddata"]);
  if (f["elementtype"] != "MET_SHORT")
    d.why = cat("element type '", f["elementtype"], "' (MET_SHORT streams)");
  else if (compressed == "true")
    d.why = "compressed data";
  else if (f["elementdatafile"].empty() || f["elementdatafile"] == "LIST" ||
           f["elementdatafile"].find('%') != std::string::npos)
    d.why = "a list of data files";
  if (!d.why.empty()) return d;
  const std::string msb = lowerCase(!f["binarydatabyteordermsb"].empty() ? f["binarydatabyteordermsb"]
                                                                         : f["elementbyteordermsb"]);
  d.bigEndian = msb == "true";
  if (f["elementdatafile"] == "LOCAL") {
    d.file = path;
    d.offset = static_cast<std::uint64_t>(in.tellg());
    return d;
  }
  const std::string data = f["elementdatafile"];
  d.file = fs::path(data).is_absolute() ? data : (fs::path(path).parent_path() / data).string();
  const long long header = f["headersize"].empty() ? 0 : std::stoll(f["headersize"]);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(d.file, ec);
  d.offset = header >= 0 ? static_cast<std::uint64_t>(header) : (size >= dataBytes ? size - dataBytes : 0);
  return d;
}
} // namespace

std::shared_ptr<const VolumeSource> openVolumeSource(const std::string& path, std::string* why) {
  const std::string ext = lowerCase(fs::path(path).extension().string());
  if (ext != ".nrrd" && ext != ".nhdr" && ext != ".mha" && ext != ".mhd") {
    *why = "only raw NRRD and MetaImage files are read slab by slab";
    return nullptr;
  }
  const Geometry g = readVolumeGeometry(path);
  const std::uint64_t bytes = static_cast<std::uint64_t>(g.voxelCount()) * 2;
  const DataPlace d = ext == ".nrrd" || ext == ".nhdr" ? nrrdPlace(path) : metaPlace(path, bytes);
  if (!d.why.empty()) {
    *why = d.why;
    return nullptr;
  }
  std::error_code ec;
  const std::uint64_t size = fs::file_size(d.file, ec);
  if (ec) throw Error(cat("'", path, "': its data file '", d.file, "' cannot be read: ", ec.message()));
  if (size < d.offset + bytes)
    throw Error(cat("'", path, "': the data ends after ", size > d.offset ? size - d.offset : 0, " of ",
                    bytes, " bytes"));
  return std::make_shared<RawFileSource>(g, d.file, d.offset, d.bigEndian, path);
}

} // namespace lao
