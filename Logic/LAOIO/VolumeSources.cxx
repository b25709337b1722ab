// Volume files read slab by slab (LAOCore/VolumeSource.h): int16 NRRD (.nrrd, .nhdr; raw, or gzip inflated
// once, in order, into an unnamed temporary file) and raw MetaImage (.mha, .mhd). ITK reads the header's
// geometry (the same as readVolumeFile's); the data's place, type, encoding and byte order come from the
// header's own fields, and slices are read with positioned reads.
#include "IOInternal.h"
#include "LAOCore/Error.h"
#include "LAOIO/VolumeIO.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>
#include <zlib.h>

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
  // Over a file already open (the inflated copy of a gzip NRRD), which it closes.
  RawFileSource(Geometry g, int fd, bool bigEndian, std::string source)
      : g_(g), file_(cat("the inflated copy of '", source, "'")), offset_(0), swap_(bigEndian),
        source_(std::move(source)), fd_(fd) {}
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
  bool bigEndian = false, gzip = false;
};

// The gzip (or zlib: compressed MetaImage) stream of `file` from `offset` inflated into an unnamed file in
// the temporary folder (gone when closed): `bytes` of voxels, read once in order. -1 with *why when there is
// no room for it.
int inflateToTemporary(const std::string& file, std::uint64_t offset, std::uint64_t bytes, std::string* why) {
  const std::string dir = fs::temp_directory_path().string();
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) == 0 && static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize < bytes) {
    *why = cat("gzip data needs ", bytes / 1048576, " MiB free in ", dir, " for its inflated copy");
    return -1;
  }
  const int out = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (out < 0) {
    *why = cat("no unnamed temporary file in ", dir, " (", std::strerror(errno), ")");
    return -1;
  }
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw Error("zlib: cannot start inflating");
  std::vector<unsigned char> src(1 << 20), dst(4 << 20);
  std::uint64_t written = 0;
  int rc = Z_OK;
  try {
    while (rc != Z_STREAM_END) {
      if (z.avail_in == 0) {
        in.read(reinterpret_cast<char*>(src.data()), static_cast<std::streamsize>(src.size()));
        z.next_in = src.data();
        z.avail_in = static_cast<uInt>(in.gcount());
        if (z.avail_in == 0) break; // the file ends before the stream does
      }
      z.next_out = dst.data();
      z.avail_out = static_cast<uInt>(dst.size());
      rc = inflate(&z, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END)
        throw Error(cat("'", file, "': its gzip data is damaged after ", written, " bytes (zlib ", rc, ")"));
      const std::size_t n = dst.size() - z.avail_out;
      for (std::size_t done = 0; done < n;) {
        const ssize_t w = ::write(out, dst.data() + done, n - done);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) throw Error(cat("cannot write the inflated copy of '", file, "': ", std::strerror(errno)));
        done += static_cast<std::size_t>(w);
      }
      written += n;
    }
  } catch (...) {
    inflateEnd(&z);
    ::close(out);
    throw;
  }
  inflateEnd(&z);
  if (written < bytes) {
    ::close(out);
    throw Error(cat("'", file, "': the gzip data ends after ", written, " of ", bytes, " bytes"));
  }
  return out;
}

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
  else if (encoding != "raw" && encoding != "gzip" && encoding != "gz")
    d.why = cat("encoding '", encoding, "' (raw and gzip stream)");
  else if ((!skip.empty() && skip != "0") || (!lines.empty() && lines != "0"))
    d.why = "a byte or line skip";
  else if (data.find(' ') != std::string::npos || data == "LIST")
    d.why = "a list of data files";
  if (!d.why.empty()) return d;
  d.bigEndian = lowerCase(f["endian"]) == "big";
  d.gzip = encoding != "raw";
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
  d.gzip = compressed == "true"; // a zlib stream: inflated once, as gzip NRRD (inflateToTemporary)
  if (f["elementtype"] != "MET_SHORT")
    d.why = cat("element type '", f["elementtype"], "' (MET_SHORT streams)");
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
  // HeaderSize -1: the data is the file's last bytes (raw only; a compressed stream starts at its header).
  d.offset = header >= 0 || d.gzip ? static_cast<std::uint64_t>(std::max(0LL, header))
                                   : (size >= dataBytes ? size - dataBytes : 0);
  return d;
}
} // namespace

std::shared_ptr<const VolumeSource> openVolumeSource(const std::string& path, std::string* why,
                                                     const std::string& seriesUid,
                                                     std::vector<std::string>* warnings) {
  const std::string ext = lowerCase(fs::path(path).extension().string());
  if (fs::is_directory(path)) return detail::openDicomSource(path, seriesUid, why, warnings);
  if (ext == ".dcm")
    return detail::openDicomSource(fs::path(path).parent_path().string(), seriesUid, why, warnings);
  if (ext != ".nrrd" && ext != ".nhdr" && ext != ".mha" && ext != ".mhd") {
    *why = "only raw NRRD and MetaImage files and DICOM series are read slab by slab";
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
  if (d.gzip) {
    const int fd = inflateToTemporary(d.file, d.offset, bytes, why);
    return fd < 0 ? nullptr : std::make_shared<RawFileSource>(g, fd, d.bigEndian, path);
  }
  if (size < d.offset + bytes)
    throw Error(cat("'", path, "': the data ends after ", size > d.offset ? size - d.offset : 0, " of ",
                    bytes, " bytes"));
  return std::make_shared<RawFileSource>(g, d.file, d.offset, d.bigEndian, path);
}

} // namespace lao
