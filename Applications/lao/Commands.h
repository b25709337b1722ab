#pragma once
#include <string>
#include <vector>

namespace lao::cli {
// Each returns the process exit status; errors are thrown as lao::Error and reported by main().
int runInfo(const std::vector<std::string>& args);
int runCompute(const std::vector<std::string>& args);
int runRender(const std::vector<std::string>& args);
int runPresets(const std::vector<std::string>& args);
int runPhantom(const std::vector<std::string>& args);
int runCompare(const std::vector<std::string>& args);
} // namespace lao::cli
