// Series discovery (ITK GDCMSeriesFileNames), per-file headers (gdcm::Scanner), sorting along the slice
// normal and the regularity checks that decide between a plain stack, resampling and refusal.
#include "LAOIO/IOInternal.h"

#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace lao::detail {
namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kModality(0x0008, 0x0060), kDescription(0x0008, 0x103e),
    kIpp(0x0020, 0x0032), kIop(0x0020, 0x0037), kPixelSpacing(0x0028, 0x0030), kRows(0x0028, 0x0010),
    kColumns(0x0028, 0x0011), kSamplesPerPixel(0x0028, 0x0002), kPhotometric(0x0028, 0x0004);

// Parses a backslash-separated DICOM DS/IS value; returns how many numbers were read.
int parseNumbers(const char* text, double* out, int maxCount) {
  if (!text) return 0;
  int n = 0;
  const char* p = text;
  while (n < maxCount && *p) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) break;
    out[n++] = v;
    p = end;
    while (*p == ' ' || *p == '\\') ++p;
  }
  return n;
}

std::string value(const gdcm::Scanner& s, const std::string& file, const gdcm::Tag& tag) {
  const char* v = s.GetValue(file.c_str(), tag);
  return v ? trim(v) : std::string();
}

SliceHeader readHeader(const gdcm::Scanner& s, const std::string& file) {
  SliceHeader h;
  h.file = file;
  double v[6];
  if (parseNumbers(s.GetValue(file.c_str(), kIpp), v, 3) == 3) {
    h.ipp = {v[0], v[1], v[2]};
    h.hasIpp = true;
  }
  if (parseNumbers(s.GetValue(file.c_str(), kIop), v, 6) == 6) {
    h.row = {v[0], v[1], v[2]};
    h.col = {v[3], v[4], v[5]};
    h.hasIop = true;
  }
  if (parseNumbers(s.GetValue(file.c_str(), kPixelSpacing), v, 2) == 2) {
    h.pixelSpacing = {v[0], v[1]};
    h.hasPixelSpacing = true;
  }
  if (parseNumbers(s.GetValue(file.c_str(), kRows), v, 1) == 1) h.rows = static_cast<int>(v[0]);
  if (parseNumbers(s.GetValue(file.c_str(), kColumns), v, 1) == 1) h.columns = static_cast<int>(v[0]);
  if (parseNumbers(s.GetValue(file.c_str(), kSamplesPerPixel), v, 1) == 1) h.samples = static_cast<int>(v[0]);
  if (const char* p = s.GetValue(file.c_str(), kPhotometric)) h.photometric = trim(p);
  return h;
}

std::string fileName(const std::string& path) {
  return fs::path(path).filename().string();
}

// Files worth a warning when no series claims them: DICOM by name or by the "DICM" magic at byte 128
// (README/LICENSE files beside a series are not).
bool looksLikeDicom(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".dcm" || ext == ".dicom" || ext == ".ima") return true;
  std::ifstream in(path, std::ios::binary);
  char magic[132] = {};
  return in.read(magic, sizeof magic) && std::string(magic + 128, 4) == "DICM";
}

std::string vecString(const glm::dvec3& v) {
  return cat("(", v.x, ", ", v.y, ", ", v.z, ")");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Joins at most `shown` items and says how many more there were.
std::string joinSome(const std::vector<std::string>& items, std::size_t shown = 4) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < shown; ++i) s += (i ? "; " : "") + items[i];
  if (items.size() > shown) s += cat("; and ", items.size() - shown, " more");
  return s;
}

// A DICOM Part 10 file: "DICM" after the 128-byte preamble.
bool hasPart10Magic(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  in.seekg(128);
  return in.read(magic, 4) && std::string(magic, 4) == "DICM";
}

// The VRs of DICOM PS3.5 with a 4-byte length (after 2 reserved bytes) and those with a 2-byte one.
const std::set<std::string> longVRs = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                       "SV", "UC", "UN", "UR", "UT", "UV"};
const std::set<std::string> shortVRs = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO",
                                        "LT", "PN", "SH", "SL", "SS", "ST", "TM", "UI", "UL", "US"};

// GDCM (Debian's 3.0) asserts, aborting the process, on a Part 10 file whose file meta information (group
// 0002, explicit VR little endian after the preamble) ends early or is malformed. Checked here first: the
// reason in words, or "" when the group reads to its end (*dataSet: where the data set starts).
std::string damagedMetaInformation(const std::string& file, std::streamoff* dataSet = nullptr) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  std::streamoff at = 132, groupEnd = -1; // after preamble + "DICM"; (0002,0000) says where the group ends
  auto u16 = [](const unsigned char* b) { return static_cast<unsigned>(b[0] | (b[1] << 8)); };
  auto tag = [](unsigned element) {
    std::ostringstream t;
    t << "(0002," << std::hex << std::setw(4) << std::setfill('0') << element << ")";
    return t.str();
  };
  for (int elements = 0;; ++elements) {
    unsigned char h[12];
    in.seekg(at);
    if (at + 8 > size) // GDCM asserts on a file that ends with its meta information, too
      return elements
                 ? cat("it ends at byte ", size, " right after its file meta information, with no data set")
                 : cat("it ends at byte ", size, " inside its file meta information");
    in.read(reinterpret_cast<char*>(h), 8);
    if (u16(h) != 0x0002) {
      if (!elements) return "its file meta information (group 0002) is missing";
      if (groupEnd >= 0 && groupEnd != at) // GDCM reads the group by its stated length, and asserts
        return cat("its group length (0002,0000) says the meta information ends at byte ", groupEnd, ", not ",
                   at);
      if (dataSet) *dataSet = at;
      return {};
    }
    const std::string vr(reinterpret_cast<const char*>(h + 4), 2);
    const bool longLength = longVRs.count(vr) > 0;
    if (!longLength && !shortVRs.count(vr))
      return cat("element ", tag(u16(h + 2)), " at byte ", at, " has no valid VR");
    std::streamoff length = u16(h + 6), header = 8;
    if (longLength) {
      if (at + 12 > size) return cat("it ends at byte ", size, " inside its file meta information");
      in.read(reinterpret_cast<char*>(h + 8), 4);
      length =
          static_cast<std::streamoff>(h[8] | (h[9] << 8) | (h[10] << 16)) + (std::streamoff(h[11]) << 24);
      header = 12;
    }
    if (at + header + length > size)
      return cat("element ", tag(u16(h + 2)), " of ", length, " bytes runs past its end at byte ", size);
    if (u16(h + 2) == 0 && vr == "UL" && length == 4) {
      unsigned char v[4];
      in.read(reinterpret_cast<char*>(v), 4);
      groupEnd = at + header + length + static_cast<std::streamoff>(v[0] | (v[1] << 8) | (v[2] << 16)) +
                 (std::streamoff(v[3]) << 24);
    }
    at += header + length;
  }
}

// GDCM allocates (and zeroes) what an element's length field claims before it reads the value: a 3 kB
// file whose data set claims 1 GB costs 1 GB and seconds, each time it is read (a fuzz finding). The data
// set's elements are walked here, into sequences and their items (whose headers carry no VR), and one whose
// value runs past the end of the file is damaged. The walk stops at the pixel data. VRs are told apart per
// element: explicit when two letters of a known VR follow the tag, else implicit little endian.
std::string damagedDataSet(const std::string& file, std::streamoff at) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  while (at + 8 <= size) {
    unsigned char h[12];
    in.seekg(at);
    if (!in.read(reinterpret_cast<char*>(h), 8)) return {};
    const unsigned group = h[0] | (h[1] << 8), element = h[2] | (h[3] << 8);
    if (group == 0xFFFE) { // an item or a delimiter: step into the item, past the delimiter
      at += 8;
      continue;
    }
    const std::string vr(reinterpret_cast<const char*>(h + 4), 2);
    std::streamoff header = 8;
    std::uint64_t length = 0;
    if (longVRs.count(vr)) {
      if (at + 12 > size || !in.read(reinterpret_cast<char*>(h + 8), 4)) return {};
      length = h[8] | (h[9] << 8) | (h[10] << 16) | (std::uint64_t(h[11]) << 24);
      header = 12;
    } else if (shortVRs.count(vr)) {
      length = h[6] | (h[7] << 8);
    } else {
      length = h[4] | (h[5] << 8) | (h[6] << 16) | (std::uint64_t(h[7]) << 24); // implicit VR
    }
    // The pixel data ends the walk: encapsulated (undefined length) it holds fragments; else its length
    // is checked against the file here and against the image size with the series (checkPixelData).
    const bool pixelData = group == 0x7FE0 && element == 0x0010;
    if (pixelData && length == 0xFFFFFFFFu) return {};
    if (length == 0xFFFFFFFFu || vr == "SQ") { // its items follow
      at += header;
      continue;
    }
    if (std::uint64_t(at + header) + length > std::uint64_t(size)) {
      if (pixelData) // a cut file, or a claim of gigabytes (a fuzz finding: GDCM allocated 4 GB for it)
        return cat("its pixel data at byte ", at, " needs ", length, " bytes, but the file ends at byte ",
                   size, ": it is truncated");
      std::ostringstream t;
      t << "(" << std::hex << std::setw(4) << std::setfill('0') << group << "," << std::setw(4) << element
        << ")";
      return cat("element ", t.str(), " at byte ", at, " claims ", length,
                 " bytes, but the file ends at byte ", size);
    }
    if (pixelData) return {};
    at += header + static_cast<std::streamoff>(length);
  }
  return {};
}

// GDCM (Debian's 3.0) asserts on some damaged files beyond the meta information (a data set it cannot
// follow), which would abort this process. So GDCM first reads every file in a child process, which
// reports through a pipe which file it is at: a child that dies names the file. Returns "" when all read,
// or the file's name. The child only reads and leaves with _exit; if it does not finish in time (a lock
// another thread of this process held at the fork), the probe is given up and the scan goes on as before.
std::string fileThatCrashesGDCM(const std::vector<std::string>& files) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {};
  }
  if (child == 0) {
    ::close(fds[0]);
    if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) ::dup2(null, 2);    // its assert's text
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL); // die, not report

    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::uint32_t index = static_cast<std::uint32_t>(i);
      if (::write(fds[1], &index, sizeof index) != sizeof index) ::_exit(0);
      gdcm::ImageReader reader;
      reader.SetFileName(files[i].c_str());
      reader.Read();
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::uint32_t last = 0, index = 0;
  bool started = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30 + files.size() / 10);
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, 200) > 0) {
      const ssize_t n = ::read(fds[0], &index, sizeof index);
      if (n == sizeof index) {
        last = index;
        started = true;
        continue;
      }
      if (n == 0) break; // the child closed the pipe: it exited
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      ::close(fds[0]);
      return {};
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (WIFEXITED(status) || !started) return {};
  return files[last];
}

} // namespace

std::string damagedPart10File(const std::string& file) {
  if (!hasPart10Magic(file)) return {};
  std::streamoff dataSet = -1;
  std::string why = damagedMetaInformation(file, &dataSet);
  if (why.empty() && dataSet > 0) why = damagedDataSet(file, dataSet);
  return why;
}

std::string damagedRawDataSet(const std::string& file) {
  return hasPart10Magic(file) ? std::string() : damagedDataSet(file, 0);
}

namespace {
// Grouped by SeriesInstanceUID only (the files GDCM cannot parse, or without one, belong to none): extra
// tags (series number, thickness, ...) would split a series users name by UID; consistency within a
// series is checked in planSeriesLayout.
std::vector<std::vector<std::string>> groupBySeries(const std::vector<std::string>& files) {
  std::map<std::string, std::vector<std::string>> byUid;
  gdcm::Scanner uids;
  uids.AddTag(kSeriesUid);
  uids.Scan(files);
  for (const std::string& f : files)
    if (uids.IsKey(f.c_str()))
      if (const char* v = uids.GetValue(f.c_str(), kSeriesUid); v && !detail::trim(v).empty())
        byUid[detail::trim(v)].push_back(f);
  std::vector<std::vector<std::string>> groups;
  for (auto& [uid, g] : byUid) groups.push_back(std::move(g));
  return groups;
}

// Sort along the normal of the first slice; without full geometry keep ITK's order (reading refuses).
void sortAlongNormal(std::vector<SliceHeader>& slices) {
  const bool sortable =
      std::all_of(slices.begin(), slices.end(), [](const SliceHeader& h) { return h.hasIpp && h.hasIop; });
  if (!sortable) return;
  const glm::dvec3 n = glm::normalize(glm::cross(slices.front().row, slices.front().col));
  for (SliceHeader& h : slices) h.position = glm::dot(h.ipp, n);
  std::stable_sort(slices.begin(), slices.end(), [](const SliceHeader& a, const SliceHeader& b) {
    return a.position != b.position ? a.position < b.position : a.file < b.file;
  });
}
} // namespace

std::vector<SeriesScan> scanDicomFolder(const std::string& folder) {
  const QuietLibraries gdcmQuiet; // GDCM prints its own multi-line errors (a duplicated slice position)
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw Error(cat("DICOM folder '", folder, "' does not exist"));
  if (!fs::is_directory(folder, ec)) throw Error(cat("'", folder, "' is not a folder"));
  std::set<std::string> allFiles;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file(ec)) allFiles.insert(e.path().string());
  if (ec) throw Error(cat("cannot list DICOM folder '", folder, "': ", ec.message()));
  if (allFiles.empty()) throw Error(cat("DICOM folder '", folder, "' is empty (no files)"));

  for (const std::string& f : allFiles)
    if (const std::string why = damagedPart10File(f); !why.empty())
      throw Error(cat("DICOM folder '", folder, "': '", fileName(f), "' is damaged (", why,
                      "): the DICOM reader cannot skip it; move it out of the folder"));
  // A file without the Part 10 preamble goes to GDCM as a raw data set, and GDCM allocates what a damaged
  // length claims (a fuzz finding: 1 GB and seconds for a 3 kB file). One whose walk finds such a claim is
  // left out, as a stray file (a README beside the series) always was; named in the warning if it is a .dcm.
  std::vector<std::string> accepted;
  for (const std::string& f : allFiles)
    if (damagedRawDataSet(f).empty()) accepted.push_back(f);
  if (const std::string bad = fileThatCrashesGDCM(accepted); !bad.empty())
    throw Error(cat("DICOM folder '", folder, "': '", fileName(bad),
                    "' is damaged (the DICOM library stops on it): move it out of the folder"));

  const std::vector<std::vector<std::string>> groups = groupBySeries(accepted);
  if (groups.empty())
    throw Error(cat("no DICOM files among the ", allFiles.size(), " files in folder '", folder, "'"));

  gdcm::Scanner scanner;
  for (const gdcm::Tag& t : {kSeriesUid, kModality, kDescription, kIpp, kIop, kPixelSpacing, kRows, kColumns,
                             kSamplesPerPixel, kPhotometric})
    scanner.AddTag(t);
  std::vector<std::string> claimed;
  for (const auto& g : groups) claimed.insert(claimed.end(), g.begin(), g.end());
  scanner.Scan(claimed);

  std::set<std::string> claimedSet;
  std::vector<SeriesScan> result;
  for (const auto& files : groups) {
    SeriesScan s;
    s.folder = folder;
    for (const std::string& f : files) {
      if (!scanner.IsKey(f.c_str())) continue; // ITK listed it but its header cannot be parsed
      s.slices.push_back(readHeader(scanner, f));
      claimedSet.insert(fs::path(f).string());
    }
    if (s.slices.empty()) continue;
    const std::string& first = s.slices.front().file;
    s.info.uid = value(scanner, first, kSeriesUid);
    s.info.modality = value(scanner, first, kModality);
    s.info.description = value(scanner, first, kDescription);
    s.info.rows = s.slices.front().rows;
    s.info.columns = s.slices.front().columns;
    sortAlongNormal(s.slices);
    for (const SliceHeader& h : s.slices) s.info.files.push_back(h.file);
    s.info.sliceCount = s.slices.size();
    result.push_back(std::move(s));
  }
  if (result.empty())
    throw Error(
        cat("no readable DICOM files among the ", allFiles.size(), " files in folder '", folder, "'"));
  std::vector<std::string> ignored;
  for (const std::string& f : allFiles)
    if (!claimedSet.count(f) && looksLikeDicom(f)) ignored.push_back(f);
  for (SeriesScan& s : result) s.ignoredFiles = ignored;
  std::stable_sort(result.begin(), result.end(), [](const SeriesScan& a, const SeriesScan& b) {
    return a.info.sliceCount > b.info.sliceCount;
  });
  return result;
}

namespace {
// Every slice a grey CT slice with position, orientation and spacing, all of one size, spacing and
// orientation (throws naming the file and the tag).
void checkSlices(const std::vector<SliceHeader>& sl, const std::string& what) {
  for (const SliceHeader& h : sl) {
    if (h.samples != 1) // colour (RGB, YBR) pixels: a photo or a screenshot, not CT values
      throw Error(cat(what, ": '", h.file, "' has ", h.samples, " samples per pixel (",
                      h.photometric.empty() ? std::string("colour") : h.photometric,
                      "): expected 1, a grey CT slice"));
    if (!h.hasIpp) throw Error(cat(what, ": '", h.file, "' has no ImagePositionPatient (0020,0032)"));
    if (!h.hasIop) throw Error(cat(what, ": '", h.file, "' has no ImageOrientationPatient (0020,0037)"));
    if (!h.hasPixelSpacing) throw Error(cat(what, ": '", h.file, "' has no PixelSpacing (0028,0030)"));
    if (h.rows <= 0 || h.columns <= 0)
      throw Error(cat(what, ": '", h.file, "' has ", h.columns, " x ", h.rows, " pixels, expected >= 1"));
    if (!(h.pixelSpacing[0] > 0.0) || !(h.pixelSpacing[1] > 0.0))
      throw Error(cat(what, ": '", h.file, "' has PixelSpacing ", h.pixelSpacing[0], "\\", h.pixelSpacing[1],
                      ", expected > 0"));
  }
  const SliceHeader& f = sl.front();
  for (const SliceHeader& h : sl) {
    if (h.rows != f.rows || h.columns != f.columns)
      throw Error(cat(what, ": '", h.file, "' has ", h.columns, " x ", h.rows, " pixels but '", f.file,
                      "' has ", f.columns, " x ", f.rows));
    if (glm::length(h.pixelSpacing - f.pixelSpacing) > 1e-4)
      throw Error(cat(what, ": '", h.file, "' has PixelSpacing ", h.pixelSpacing[0], "\\", h.pixelSpacing[1],
                      " but '", f.file, "' has ", f.pixelSpacing[0], "\\", f.pixelSpacing[1]));
    if (glm::length(h.row - f.row) > 1e-4 || glm::length(h.col - f.col) > 1e-4)
      throw Error(cat(what, ": orientation changes within the series: '", h.file, "' has row ",
                      vecString(h.row), " column ", vecString(h.col), " but '", f.file, "' has row ",
                      vecString(f.row), " column ", vecString(f.col)));
  }
  const double lr = glm::length(f.row), lc = glm::length(f.col);
  if (lr < 0.5 || lc < 0.5 || glm::length(glm::cross(f.row, f.col)) < 0.1 * lr * lc)
    throw Error(cat(what, ": ImageOrientationPatient row ", vecString(f.row), " column ", vecString(f.col),
                    " in '", f.file, "' does not span a plane"));
  for (std::size_t i = 0; i + 1 < sl.size(); ++i)
    if (sl[i + 1].position - sl[i].position < 1e-3)
      throw Error(cat(what, ": '", fileName(sl[i].file), "' and '", fileName(sl[i + 1].file),
                      "' lie at the same position ", sl[i].position,
                      " mm along the slice normal (duplicate slices?)"));
}

// Gantry tilt / shear: consecutive positions must differ only along the normal w. "" when they do.
std::string tiltIssue(const std::vector<SliceHeader>& sl, const glm::dvec3& w) {
  const SliceHeader& f = sl.front();
  const double inPlaneTol = std::max(0.01, 0.01 * std::min(f.pixelSpacing[0], f.pixelSpacing[1]));
  double worstOffset = 0.0;
  std::size_t worst = 0;
  for (std::size_t i = 1; i < sl.size(); ++i) {
    const glm::dvec3 q = sl[i].ipp - f.ipp;
    const double off = glm::length(q - glm::dot(q, w) * w);
    if (off > worstOffset) worstOffset = off, worst = i;
  }
  if (worstOffset <= inPlaneTol) return {};
  const double angle = std::atan2(worstOffset, sl[worst].position - f.position) * 180.0 / M_PI;
  return cat("slice positions are not along the slice normal (gantry tilt or shear): '",
             fileName(sl[worst].file), "' is displaced ", worstOffset, " mm within the slice plane from '",
             fileName(f.file), "' (", angle, " degrees)");
}

// Missing slices and uneven gaps into `issues`; returns the median gap (1 for a single slice).
double gapIssues(const std::vector<SliceHeader>& sl, std::vector<std::string>& issues) {
  if (sl.size() < 2) return 1.0;
  std::vector<double> gaps;
  for (std::size_t i = 0; i + 1 < sl.size(); ++i) gaps.push_back(sl[i + 1].position - sl[i].position);
  const double m = median(gaps);
  const double tol = std::max(0.01, 0.01 * m);
  std::vector<std::string> missing, uneven;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const double g = gaps[i];
    if (std::abs(g - m) <= tol) continue;
    const std::string where = cat(" between ", sl[i].position, " mm ('", fileName(sl[i].file), "') and ",
                                  sl[i + 1].position, " mm ('", fileName(sl[i + 1].file), "')");
    const double k = std::round(g / m);
    if (k >= 2 && std::abs(g - k * m) <= tol * k)
      missing.push_back(cat(k - 1, " slice(s) missing: gap of ", g, " mm", where));
    else
      uneven.push_back(cat("gap of ", g, " mm", where));
  }
  if (!missing.empty())
    issues.push_back(cat("missing slices (slice spacing ", m, " mm): ", joinSome(missing)));
  if (!uneven.empty())
    issues.push_back(
        cat("non-uniform slice spacing (median ", m, " mm, tolerance ", tol, " mm): ", joinSome(uneven)));
  return m;
}

// The regular grid covering every slice's footprint on the axes of g.direction, spacing g.spacing.
void coverSlices(const std::vector<SliceHeader>& sl, Geometry& g) {
  const glm::dvec3 u = g.direction[0], v = g.direction[1], w = g.direction[2];
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const SliceHeader& h : sl)
    for (int c = 0; c < 4; ++c) {
      const glm::dvec3 p = h.ipp + double(c & 1 ? h.columns - 1 : 0) * h.pixelSpacing[1] * h.row +
                           double(c & 2 ? h.rows - 1 : 0) * h.pixelSpacing[0] * h.col;
      const glm::dvec3 q(glm::dot(p, u), glm::dot(p, v), glm::dot(p, w));
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
  for (int a = 0; a < 3; ++a)
    g.dims[a] = static_cast<int>(std::floor((hi[a] - lo[a]) / g.spacing[a] + 1e-3)) + 1;
  g.origin = lo.x * u + lo.y * v + lo.z * w;
}
} // namespace

SeriesLayout planSeriesLayout(const SeriesScan& series, bool allowResample) {
  const auto& sl = series.slices;
  const std::string what = cat("DICOM series ", series.info.uid, " in '", series.folder, "'");
  checkSlices(sl, what);
  const SliceHeader& f = sl.front();
  std::vector<std::string> issues;
  const double lr = glm::length(f.row), lc = glm::length(f.col), rc = glm::dot(f.row, f.col);
  if (std::abs(lr - 1) > 1e-3 || std::abs(lc - 1) > 1e-3 || std::abs(rc) > 1e-3)
    issues.push_back(cat("ImageOrientationPatient row ", vecString(f.row), " column ", vecString(f.col),
                         " is not orthonormal (|row| = ", lr, ", |column| = ", lc, ", row.column = ", rc,
                         ")"));
  // The output frame: row direction, column direction made orthogonal to it, and the slice normal.
  const glm::dvec3 u = glm::normalize(f.row);
  const glm::dvec3 v = glm::normalize(f.col - glm::dot(f.col, u) * u);
  const glm::dvec3 w = glm::cross(u, v);
  if (const std::string tilt = tiltIssue(sl, w); !tilt.empty()) issues.push_back(tilt);
  const double medianGap = gapIssues(sl, issues);
  const std::size_t n = sl.size();
  const double spacingZ = n < 2 ? 1.0
                          : allowResample && !issues.empty()
                              ? medianGap
                              : (sl.back().position - f.position) / double(n - 1);

  SeriesLayout layout;
  Geometry& g = layout.geometry;
  g.direction = glm::dmat3(u, v, w);
  g.spacing = {f.pixelSpacing[1], f.pixelSpacing[0], spacingZ};
  if (issues.empty()) {
    g.dims = {f.columns, f.rows, static_cast<int>(n)};
    g.origin = f.ipp;
    g.validate(what.c_str());
    return layout;
  }
  if (!allowResample)
    throw Error(cat(what, ": ", joinSome(issues),
                    ". Set ReadOptions::resample (CLI --resample) to resample it onto a "
                    "regular grid"));
  coverSlices(sl, g); // planes spaced by the median gap
  g.validate(what.c_str());
  layout.resample = true;
  layout.resampleReason = joinSome(issues);
  return layout;
}

} // namespace lao::detail

namespace lao {
std::vector<DicomSeriesInfo> listDicomSeries(const std::string& folder) {
  std::vector<DicomSeriesInfo> out;
  for (detail::SeriesScan& s : detail::scanDicomFolder(folder)) out.push_back(std::move(s.info));
  return out;
}
} // namespace lao
