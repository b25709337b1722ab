// Without libFuzzer: runs a fuzz target over every file of the folders given (the seeds and every input a
// fuzz run found a problem with), so the findings stay fixed in the ordinary test suite.
#include "FuzzInput.h"

#include <cstdio>
#include <iterator>
#include <vector>

namespace {
void run(const std::filesystem::path& file, int* count) {
  std::fprintf(stderr, "%s\n", file.c_str()); // a crash names its input
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  ++*count;
}
} // namespace

// Arguments: files or folders (searched recursively).
int main(int argc, char** argv) {
  int files = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::filesystem::is_directory(argv[i])) {
      run(argv[i], &files);
      continue;
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(argv[i]))
      if (e.is_regular_file()) run(e.path(), &files);
  }
  std::printf("%d inputs ran without a crash\n", files);
  return files > 0 ? 0 : 1;
}
