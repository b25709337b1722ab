// Writes the LAO Light filter's parameter setters (into its header) and server-manager properties (into its
// XML) from the field table, so every LAO row a ParaView user sets is declared once (ParameterTable.h).
// Usage: lao-paraview-properties HEADER.in HEADER XML.in XML
#include "LAOCore/ParameterTable.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

using namespace lao;

namespace {
constexpr const char* kMarkerH = "// @LAO_PARAMETER_SETTERS@";
constexpr const char* kMarkerXML = "<!-- @LAO_PARAMETER_PROPERTIES@ -->";

bool offered(const ParameterField& f) {
  return f.isLAO() && f.offeredBy(kParaView);
}

std::string capitalised(const char* key) {
  std::string s = key;
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

std::string xmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string setters() {
  std::ostringstream s;
  for (const ParameterField& f : parameterFields()) {
    if (!offered(f)) continue;
    const std::string name = "Set" + capitalised(f.key);
    s << "  // " << f.help << "\n";
    switch (f.kind()) {
    case FieldKind::Double:
      s << "  void " << name << "(double v) { this->SetParameterNumber(\"" << f.key << "\", v); }\n";
      break;
    case FieldKind::Int:
    case FieldKind::Bool:
    case FieldKind::Enum:
      s << "  void " << name << "(int v) { this->SetParameterNumber(\"" << f.key << "\", v); }\n";
      break;
    case FieldKind::Vec3:
      s << "  void " << name << "(double x, double y, double z) { this->SetParameterVector(\"" << f.key
        << "\", x, y, z); }\n";
      break;
    default: // TFs and clip planes: their attribute text (3D Slicer's counted form)
      s << "  void " << name << "(const char* text) { this->SetParameterText(\"" << f.key << "\", text); }\n";
    }
  }
  return s.str();
}

std::string rangeDomain(const ParameterField& f, const char* type) {
  const bool lo = std::isfinite(f.range.lo), hi = std::isfinite(f.range.hi) && !f.hiField;
  if (!lo && !hi) return "";
  std::string d = std::string("        <") + type + "RangeDomain name=\"range\"";
  if (lo) d += " min=\"" + number(f.range.lo) + "\"";
  if (hi) d += " max=\"" + number(f.range.hi) + "\"";
  return d + "/>\n";
}

std::string property(const ParameterField& f, const Settings& defaults) {
  const std::string name = capitalised(f.key);
  // ParaView's own labels: the name split at its capitals ("Absorption Opacity"). No unit: ParaView's Python
  // names a property by its label without the spaces (light.Radius), and the unit is in the help text. (The
  // panel labels are shared by the rows of one widget: "Rays" for family and subdivision.)
  std::string label;
  for (char c : name)
    label += std::string(std::isupper(static_cast<unsigned char>(c)) && !label.empty() ? " " : "") + c;
  const std::string head =
      " name=\"" + name + "\" label=\"" + xmlEscaped(label) + "\" command=\"Set" + name + "\"";
  const std::string doc = "        <Documentation>" + xmlEscaped(fieldHelp(f)) + "</Documentation>\n";
  std::ostringstream s;
  switch (f.kind()) {
  case FieldKind::Double:
    s << "      <DoubleVectorProperty" << head << " number_of_elements=\"1\" default_values=\""
      << number(numericValue(f, defaults)) << "\">\n"
      << rangeDomain(f, "Double") << doc << "      </DoubleVectorProperty>\n";
    break;
  case FieldKind::Int:
    s << "      <IntVectorProperty" << head << " number_of_elements=\"1\" default_values=\""
      << number(numericValue(f, defaults)) << "\">\n"
      << rangeDomain(f, "Int") << doc << "      </IntVectorProperty>\n";
    break;
  case FieldKind::Bool:
    s << "      <IntVectorProperty" << head << " number_of_elements=\"1\" default_values=\""
      << number(numericValue(f, defaults)) << "\">\n        <BooleanDomain name=\"bool\"/>\n"
      << doc << "      </IntVectorProperty>\n";
    break;
  case FieldKind::Enum: {
    const EnumRef& e = std::get<EnumRef>(f.slot);
    s << "      <IntVectorProperty" << head << " number_of_elements=\"1\" default_values=\""
      << e.get(defaults) << "\">\n        <EnumerationDomain name=\"enum\">\n";
    for (int i = 0; i < e.count; ++i)
      s << "          <Entry value=\"" << i << "\" text=\"" << xmlEscaped(e.names[i]) << "\"/>\n";
    s << "        </EnumerationDomain>\n" << doc << "      </IntVectorProperty>\n";
    break;
  }
  case FieldKind::Vec3: {
    const glm::dvec3 v = fieldValue<glm::dvec3>(f, defaults);
    s << "      <DoubleVectorProperty" << head << " number_of_elements=\"3\" default_values=\"" << number(v.x)
      << " " << number(v.y) << " " << number(v.z) << "\">\n"
      << doc << "      </DoubleVectorProperty>\n";
    break;
  }
  default:
    s << "      <StringVectorProperty" << head << " number_of_elements=\"1\" default_values=\""
      << xmlEscaped(formatField(f, defaults)) << "\">\n"
      << doc << "      </StringVectorProperty>\n";
  }
  return s.str();
}

std::string properties() {
  const Settings defaults;
  std::string s;
  for (const ParameterField& f : parameterFields())
    if (offered(f)) s += property(f, defaults);
  return s;
}

bool expand(const char* in, const char* out, const char* marker, const std::string& text) {
  std::ifstream is(in);
  std::stringstream all;
  all << is.rdbuf();
  std::string t = all.str();
  const std::size_t at = t.find(marker);
  if (!is || at == std::string::npos) {
    std::cerr << "lao-paraview-properties: " << in << ": no line '" << marker << "'\n";
    return false;
  }
  t.replace(at, std::string(marker).size(), text);
  std::ofstream os(out);
  os << t;
  return static_cast<bool>(os);
}
} // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: lao-paraview-properties HEADER.in HEADER XML.in XML\n";
    return 2;
  }
  return expand(argv[1], argv[2], kMarkerH, setters()) && expand(argv[3], argv[4], kMarkerXML, properties())
             ? 0
             : 1;
}
