// ITK's, Teem's and GDCM's reports as one line for the user, the whole text kept for --verbose.
#include "LAOIO/IOInternal.h"

#include "LAOCore/Error.h"

#include <gdcmTrace.h>

#include <iostream>
#include <regex>
#include <sstream>

namespace lao::detail {

std::string libraryCause(const std::string& text) {
  // Teem (ITK's NRRD reader) reports a chain of "[nrrd] function: message" lines; the last is the cause.
  std::string line, last;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.rfind("[nrrd] ", 0) == 0) last = line;
  std::smatch m;
  if (!last.empty()) {
    if (std::regex_search(last, m, std::regex("axis (\\d+) size is zero")))
      return cat("axis ", m[1].str(), " has size 0, expected at least 1 voxel");
    if (std::regex_search(last, m, std::regex("got only (\\d+) (\\d+)-sized things, not (\\d+)"))) {
      const long got = std::stol(m[1].str()), size = std::stol(m[2].str()), want = std::stol(m[3].str());
      return cat("data ends after ", got * size, " of ", want * size, " bytes");
    }
    if (std::regex_search(last, m, std::regex("couldn't open \"([^\"]+)\"")))
      return cat("its data file '", m[1].str(), "' cannot be opened (missing?)");
    const std::size_t colon = last.find(": ");
    return colon == std::string::npos ? last.substr(7) : last.substr(colon + 2);
  }
  // ITK: "itk::ERROR: NrrdImageIO(0x...): message" or "ITK ERROR: ...": the first line, without the prefix.
  std::istringstream first(text);
  std::getline(first, line);
  if (std::regex_search(line, m,
                        std::regex("^(itk::ERROR|ITK ERROR): [A-Za-z0-9_]+\\(0x[0-9a-f]+\\): (.*)$")))
    line = m[2].str();
  return line.empty() ? std::string("the library gave no reason") : line;
}

Error readError(const std::string& what, const std::string& libraryText) {
  return Error(cat(what, ": ", libraryCause(libraryText)), libraryText);
}

// GDCM's trace streams are process-wide: the outermost guard redirects them and puts them back.
namespace {
int quietDepth = 0;
} // namespace

QuietLibraries::QuietLibraries() {
  if (quietDepth++ > 0) return;
  gdcm::Trace::SetErrorStream(captured);
  gdcm::Trace::SetWarningStream(captured);
}

QuietLibraries::~QuietLibraries() {
  if (--quietDepth > 0) return;
  gdcm::Trace::SetErrorStream(std::cerr);
  gdcm::Trace::SetWarningStream(std::cerr);
}

} // namespace lao::detail
