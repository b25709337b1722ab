#pragma once
// A small, strict argument parser for the `lao` CLI: every option is declared, unknown ones are errors.
#include <map>
#include <string>
#include <vector>

namespace lao::cli {

struct OptionSpec {
  std::string name;    // "--size"
  std::string metavar; // "WxH"; empty for a flag
  std::string help;
  bool repeatable = false;
};

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values; // option -> values (flags get "")
  bool has(const std::string& o) const { return values.count(o) > 0; }
  const std::string& get(const std::string& o) const { return values.at(o).back(); }
  std::string get(const std::string& o, const std::string& fallback) const {
    return has(o) ? get(o) : fallback;
  }
};

// Throws lao::Error naming the option for unknown options or missing values.
ParsedArgs parse(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs);
std::string usage(const std::string& synopsis, const std::string& about,
                  const std::vector<OptionSpec>& specs);

// Value parsers with messages that name the option and the expected form.
double toDouble(const std::string& option, const std::string& value, double lo, double hi);
int toInt(const std::string& option, const std::string& value, int lo, int hi);
std::vector<double> toDoubles(const std::string& option, const std::string& value, std::size_t n); // "a,b,c"

} // namespace lao::cli
