#include "CommandLine.h"

#include "Error.h"
#include "TransferFunction.h"

#include <algorithm>
#include <sstream>

namespace lao::cli {

ParsedArgs parse(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs) {
  ParsedArgs out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-' || a == "-") {
      out.positional.push_back(a);
      continue;
    }
    std::string name = a, value;
    const bool inlineValue = a.find('=') != std::string::npos;
    if (inlineValue) {
      name = a.substr(0, a.find('='));
      value = a.substr(a.find('=') + 1);
    }
    const auto spec =
        std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == name; });
    if (spec == specs.end()) throw Error(cat("unknown option '", name, "' (see --help)"));
    if (spec->metavar.empty()) {
      if (inlineValue) throw Error(cat("option ", name, " takes no value"));
    } else if (!inlineValue) {
      if (i + 1 >= args.size()) throw Error(cat("option ", name, " needs a value ", spec->metavar));
      value = args[++i];
    }
    if (!spec->repeatable && out.has(name)) throw Error(cat("option ", name, " given twice"));
    out.values[name].push_back(value);
  }
  return out;
}

std::string usage(const std::string& synopsis, const std::string& about,
                  const std::vector<OptionSpec>& specs) {
  std::ostringstream s;
  s << "usage: " << synopsis << "\n\n" << about << "\n\noptions:\n";
  for (const OptionSpec& o : specs) {
    std::string left = "  " + o.name + (o.metavar.empty() ? "" : " " + o.metavar);
    if (left.size() < 30)
      left.resize(30, ' ');
    else
      left += "\n" + std::string(30, ' ');
    s << left << o.help << (o.repeatable ? " (repeatable)" : "") << "\n";
  }
  return s.str();
}

double toDouble(const std::string& option, const std::string& value, double lo, double hi) {
  double v = 0.0;
  try {
    v = parseDouble(value, option.c_str());
  } catch (const Error&) {
    throw Error(cat(option, " '", value, "': expected a number"));
  }
  if (v < lo || v > hi) throw Error(cat(option, " ", value, ": expected a value in [", lo, ", ", hi, "]"));
  return v;
}

int toInt(const std::string& option, const std::string& value, int lo, int hi) {
  const double v = toDouble(option, value, lo, hi);
  if (v != static_cast<int>(v)) throw Error(cat(option, " '", value, "': expected an integer"));
  return static_cast<int>(v);
}

std::vector<double> toDoubles(const std::string& option, const std::string& value, std::size_t n) {
  std::vector<double> out;
  std::stringstream in(value);
  for (std::string tok; std::getline(in, tok, ',');) {
    try {
      out.push_back(parseDouble(tok, option.c_str()));
    } catch (const Error&) {
      throw Error(cat(option, " '", value, "': '", tok, "' is not a number"));
    }
  }
  if (out.size() != n) throw Error(cat(option, " '", value, "': expected ", n, " comma-separated numbers"));
  return out;
}

} // namespace lao::cli
