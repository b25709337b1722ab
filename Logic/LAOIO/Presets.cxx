#include "LAOIO/Presets.h"

#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>
#include <variant>

namespace fs = std::filesystem;
using nlohmann::json;

namespace lao {

namespace {
constexpr const char* kFormat = "lao-preset";
constexpr int kVersion = 1;

std::string readText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(
        cat(what, " '", path, "' cannot be opened: ", fs::exists(path) ? "not readable" : "no such file"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// JSON <-> TF points: [[x, y], ...] and [[x, r, g, b], ...].
json toJson(const ScalarFunction& f) {
  json a = json::array();
  for (const ScalarPoint& p : f.points) a.push_back({p.x, p.y});
  return a;
}
json toJson(const ColorFunction& f) {
  json a = json::array();
  for (const ColorPoint& p : f.points) a.push_back({p.x, p.rgb.r, p.rgb.g, p.rgb.b});
  return a;
}
json toJson(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// Readers carry the JSON path ("lao.emission.color[2]") so an error points at the value.
struct Reader {
  const std::string& source;
  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw Error(cat(source, ": ", where, ": ", msg));
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, cat("'", j.dump(), "' is not a number"));
    return j.get<double>();
  }
  bool boolean(const json& j, const std::string& where) const {
    if (!j.is_boolean()) fail(where, cat("'", j.dump(), "' is not true/false"));
    return j.get<bool>();
  }
  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, cat("'", j.dump(), "' is not a string"));
    return j.get<std::string>();
  }
  std::vector<double> tuple(const json& j, std::size_t n, const std::string& where) const {
    if (!j.is_array() || j.size() != n)
      fail(where, cat("'", j.dump(), "' is not an array of ", n, " numbers"));
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) v.push_back(number(j[i], cat(where, "[", i, "]")));
    return v;
  }
  glm::dvec3 vec3(const json& j, const std::string& where) const {
    const auto v = tuple(j, 3, where);
    return {v[0], v[1], v[2]};
  }
  ScalarFunction scalar(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "expected an array of [x, value] points");
    ScalarFunction f;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const auto v = tuple(j[i], 2, cat(where, "[", i, "]"));
      f.points.push_back({v[0], v[1]});
    }
    return f;
  }
  ColorFunction color(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "expected an array of [x, r, g, b] points");
    ColorFunction f;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const auto v = tuple(j[i], 4, cat(where, "[", i, "]"));
      f.points.push_back({v[0], {v[1], v[2], v[3]}});
    }
    return f;
  }
  void onlyKeys(const json& j, const std::vector<std::string>& keys, const std::string& where) const {
    if (!j.is_object()) fail(where, "expected an object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
        fail(where, cat("unknown key '", it.key(), "'"));
  }
};

// The "lao" section holds the field table's LAO rows (ParameterTable.h), the "settings" section the others,
// each laid out by the row's JSON path: "radius" at the top, "emission.gain" inside "emission". One converter
// per kind of field, both directions.
std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string::size_type start = 0, dot;
  while ((dot = path.find('.', start)) != std::string::npos) {
    parts.push_back(path.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(path.substr(start));
  return parts;
}

const char* sectionName(bool lao) {
  return lao ? "lao" : "settings";
}

json fieldToJson(const ParameterField& f, const Settings& l) {
  Settings& q = const_cast<Settings&>(l); // the table's accessors only take a reference
  if ((f.kind() == FieldKind::Double || f.kind() == FieldKind::Int) && f.isSpecial(numericValue(f, l)))
    return json(f.special.name);
  return std::visit(Overloaded{
                        [&](FieldRef<double> r) { return json(r(q)); },
                        [&](FieldRef<int> r) { return json(r(q)); },
                        [&](FieldRef<bool> r) { return json(r(q)); },
                        [&](const EnumRef&) { return json(enumName(f, l)); },
                        [&](FieldRef<glm::dvec3> r) { return toJson(r(q)); },
                        [&](FieldRef<ScalarFunction> r) { return toJson(r(q)); },
                        [&](FieldRef<ColorFunction> r) { return toJson(r(q)); },
                        [&](FieldRef<std::vector<ClipPlane>> r) {
                          json planes = json::array();
                          for (const ClipPlane& c : r(q))
                            planes.push_back({{"origin", toJson(c.origin)}, {"normal", toJson(c.normal)}});
                          return planes;
                        },
                    },
                    f.slot);
}

void fieldFromJson(const Reader& rd, const ParameterField& f, const json& j, Settings& l) {
  const std::string w = cat(sectionName(f.isLAO()), ".", f.json);
  if (f.special.name && j.is_string() && j.get<std::string>() == f.special.name)
    return setNumericValue(f, l, f.special.value);
  std::visit(Overloaded{
                 [&](FieldRef<double> r) { r(l) = rd.number(j, w); },
                 [&](FieldRef<int> r) {
                   const double v = rd.number(j, w);
                   if (v != std::floor(v) || std::abs(v) > 1e9) rd.fail(w, cat(v, " is not an integer"));
                   r(l) = static_cast<int>(v);
                 },
                 [&](FieldRef<bool> r) { r(l) = rd.boolean(j, w); },
                 [&](const EnumRef&) {
                   const std::string name = rd.string(j, w);
                   if (enumIndex(f, name) < 0) rd.fail(w, cat("'", name, "': expected ", enumChoices(f)));
                   setEnumName(f, l, name);
                 },
                 [&](FieldRef<glm::dvec3> r) { r(l) = rd.vec3(j, w); },
                 [&](FieldRef<ScalarFunction> r) { r(l) = rd.scalar(j, w); },
                 [&](FieldRef<ColorFunction> r) { r(l) = rd.color(j, w); },
                 [&](FieldRef<std::vector<ClipPlane>> r) {
                   if (!j.is_array()) rd.fail(w, "expected an array of {origin, normal}");
                   std::vector<ClipPlane> planes;
                   for (std::size_t i = 0; i < j.size(); ++i) {
                     const std::string wi = cat(w, "[", i, "]");
                     rd.onlyKeys(j[i], {"origin", "normal"}, wi);
                     if (!j[i].contains("origin") || !j[i].contains("normal"))
                       rd.fail(wi, "needs both 'origin' and 'normal'");
                     planes.push_back(
                         {rd.vec3(j[i]["origin"], wi + ".origin"), rd.vec3(j[i]["normal"], wi + ".normal")});
                   }
                   r(l) = std::move(planes);
                 },
             },
             f.slot);
}

json sectionToJson(const Settings& l, bool lao) {
  json out = json::object();
  for (const ParameterField& f : parameterFields()) {
    if (f.isLAO() != lao) continue;
    json* at = &out;
    for (const std::string& part : splitPath(f.json)) at = &(*at)[part];
    *at = fieldToJson(f, l);
  }
  return out;
}

// The keys the table gives each object of a section: "" = the section itself, "emission" = "lao.emission".
std::map<std::string, std::vector<std::string>> objectKeys(bool lao) {
  std::map<std::string, std::vector<std::string>> keys;
  for (const ParameterField& f : parameterFields()) {
    if (f.isLAO() != lao) continue;
    std::string object;
    for (const std::string& part : splitPath(f.json)) {
      std::vector<std::string>& k = keys[object];
      if (std::find(k.begin(), k.end(), part) == k.end()) k.push_back(part);
      object += (object.empty() ? "" : ".") + part;
    }
  }
  return keys;
}

const json* lookup(const json& j, const std::string& path) { // nullptr when absent
  const json* at = &j;
  if (!path.empty())
    for (const std::string& part : splitPath(path)) {
      if (!at->is_object() || !at->contains(part)) return nullptr;
      at = &(*at)[part];
    }
  return at;
}

// Reads the fields present in `j` into `l` (the others keep their values); unknown keys are errors.
void sectionFromJson(const Reader& rd, const json& j, Settings& l, bool lao) {
  const std::string section = sectionName(lao);
  for (const auto& [object, keys] : objectKeys(lao)) // parents first: "" sorts before "emission"
    if (const json* o = lookup(j, object))
      rd.onlyKeys(*o, keys, object.empty() ? section : section + "." + object);
  for (const ParameterField& f : parameterFields())
    if (f.isLAO() == lao)
      if (const json* v = lookup(j, f.json)) fieldFromJson(rd, f, *v, l);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}
} // namespace

std::string presetToJsonText(const Preset& p) {
  const VolumeProperty& v = p.volumeProperty;
  json j = {{"format", kFormat},
            {"version", kVersion},
            {"name", p.name},
            {"description", p.description},
            {"volumeProperty",
             {{"colorTransfer", toJson(v.color)},
              {"scalarOpacity", toJson(v.scalarOpacity)},
              {"shade", v.shade},
              {"ambient", v.ambient},
              {"diffuse", v.diffuse},
              {"specular", v.specular},
              {"specularPower", v.specularPower}}},
            {"lao", sectionToJson(Settings(p.lao), true)}};
  if (p.hasSettings) j["settings"] = sectionToJson(p.settings, false);
  return j.dump(2) + "\n";
}

Preset presetFromJsonText(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(cat(source, ": not valid JSON (", e.what(), ")"));
  } catch (const json::exception& e) { // e.g. a number beyond double: "number overflow parsing '1e309'"
    throw Error(cat(source, ": not valid JSON (", e.what(), ")"));
  }
  const Reader r{source};
  r.onlyKeys(j, {"format", "version", "name", "description", "volumeProperty", "lao", "settings"},
             "top level");
  if (j.contains("format") && r.string(j["format"], "format") != kFormat)
    r.fail("format", cat("'", j["format"].get<std::string>(), "', expected '", kFormat, "'"));
  if (j.contains("version")) {
    const double v = r.number(j["version"], "version");
    if (v != std::floor(v) || v < 1 || v > kVersion)
      r.fail("version", cat(v, ": this build reads versions 1 to ", kVersion));
  }
  Preset p;
  p.source = source;
  if (j.contains("name")) p.name = r.string(j["name"], "name");
  if (j.contains("description")) p.description = r.string(j["description"], "description");
  if (j.contains("volumeProperty")) {
    const json& v = j["volumeProperty"];
    r.onlyKeys(v,
               {"colorTransfer", "scalarOpacity", "shade", "ambient", "diffuse", "specular", "specularPower"},
               "volumeProperty");
    VolumeProperty& vp = p.volumeProperty;
    vp.name = p.name;
    p.hasVolumeProperty = true;
    if (v.contains("colorTransfer")) vp.color = r.color(v["colorTransfer"], "volumeProperty.colorTransfer");
    if (v.contains("scalarOpacity"))
      vp.scalarOpacity = r.scalar(v["scalarOpacity"], "volumeProperty.scalarOpacity");
    if (v.contains("shade")) vp.shade = r.boolean(v["shade"], "volumeProperty.shade");
    if (v.contains("ambient")) vp.ambient = r.number(v["ambient"], "volumeProperty.ambient");
    if (v.contains("diffuse")) vp.diffuse = r.number(v["diffuse"], "volumeProperty.diffuse");
    if (v.contains("specular")) vp.specular = r.number(v["specular"], "volumeProperty.specular");
    if (v.contains("specularPower"))
      vp.specularPower = r.number(v["specularPower"], "volumeProperty.specularPower");
    try {
      vp.validate();
    } catch (const Error& e) {
      throw Error(cat(source, ": ", e.what()));
    }
  }
  if (j.contains("lao")) {
    const json& l = j["lao"];
    Settings q(p.lao);
    p.hasLao = true;
    sectionFromJson(r, l, q, true);
    p.lao = q.lao;
    try {
      p.lao.validate();
    } catch (const Error& e) {
      throw Error(cat(source, ": ", e.what()));
    }
  }
  if (j.contains("settings")) {
    p.hasSettings = true;
    sectionFromJson(r, j["settings"], p.settings, false);
    try {
      p.settings.validate();
    } catch (const Error& e) {
      throw Error(cat(source, ": ", e.what()));
    }
  }
  return p;
}

Preset readPresetJson(const std::string& path) {
  return presetFromJsonText(readText(path, "preset file"), path);
}

void writePresetJson(const Preset& p, const std::string& path) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / cat(".", target.filename().string(), ".tmp-", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << presetToJsonText(p);
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(cat("cannot write preset file '", path, "'"));
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(cat("cannot write preset file '", path, "': rename failed"));
  }
}

std::vector<Preset> readSlicerPresetsXml(const std::string& path, std::vector<std::string>* skipped) {
  const std::string text = readText(path, "Slicer presets file");
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(text.data(), text.size());
  if (!ok) throw Error(cat(path, ": not valid XML at byte ", ok.offset, " (", ok.description(), ")"));
  std::vector<Preset> out;
  int index = 0;
  // Entries sit under <MRML>; search the whole tree so a differently rooted file still loads.
  for (const pugi::xpath_node& n : doc.select_nodes("//VolumeProperty")) {
    ++index;
    AttributeMap m;
    for (const pugi::xml_attribute& a : n.node().attributes()) m[a.name()] = a.value();
    const std::string name =
        m.count("name") && !m["name"].empty() ? m["name"] : cat("VolumeProperty #", index);
    try {
      Preset p;
      p.volumeProperty = VolumeProperty::fromAttributes(m);
      p.volumeProperty.name = p.name = name;
      p.hasVolumeProperty = true;
      p.description = "3D Slicer volume rendering preset";
      p.source = path;
      out.push_back(std::move(p));
    } catch (const Error& e) {
      if (skipped) skipped->push_back(cat(name, ": ", e.what()));
    }
  }
  if (out.empty()) throw Error(cat(path, ": no readable VolumeProperty entries"));
  return out;
}

Preset readSlicerVp(const std::string& path) {
  // Slicer's .vp: one value per line: interpolation, shade, diffuse, ambient, specular, specular power,
  // scalar opacity, gradient opacity, color transfer (vtkMRMLVolumePropertyStorageNode).
  std::istringstream in(readText(path, "Slicer .vp file"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
  }
  if (lines.size() < 9)
    throw Error(cat(path, ": ", lines.size(),
                    " non-empty lines, expected 9 (interpolation, shade, diffuse, ambient, "
                    "specular, specular power, scalar opacity, gradient opacity, color transfer)"));
  const AttributeMap m = {{"shade", lines[1]},         {"diffuse", lines[2]},
                          {"ambient", lines[3]},       {"specular", lines[4]},
                          {"specularPower", lines[5]}, {"scalarOpacity", lines[6]},
                          {"colorTransfer", lines[8]}};
  Preset p;
  try {
    p.volumeProperty = VolumeProperty::fromAttributes(m);
  } catch (const Error& e) {
    throw Error(cat(path, ": ", e.what()));
  }
  p.name = p.volumeProperty.name = fs::path(path).stem().string();
  p.hasVolumeProperty = true;
  p.description = "3D Slicer .vp volume property";
  p.source = path;
  return p;
}

std::string defaultBuiltinPresetDir() {
  if (const char* env = std::getenv("LAO_PRESETS_DIR")) return env;
  const std::string exe = executableDir();
  for (const fs::path& c : {fs::path(exe) / "../share/lao/Presets", fs::path(LAO_SOURCE_PRESETS_DIR)})
    if (!c.empty() && fs::is_directory(c)) return fs::weakly_canonical(c).string();
  return LAO_SOURCE_PRESETS_DIR;
}

std::string defaultSlicerPresetsXml() {
  if (const char* env = std::getenv("LAO_SLICER_PRESETS")) return env;
  // The copy beside a checkout (../shared/data/slicer), then where a Slicer install keeps it.
  const fs::path candidates[] = {fs::path(LAO_SOURCE_PRESETS_DIR) / "../../../shared/data/slicer/presets.xml",
                                 "/usr/share/Slicer/qt-loadable-modules/VolumeRendering/presets.xml"};
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c)) return fs::weakly_canonical(c).string();
  return "";
}

std::vector<std::string> listPresetNames(const PresetSearch& search) {
  std::vector<std::string> names;
  const std::string dir = search.builtinDir.empty() ? defaultBuiltinPresetDir() : search.builtinDir;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  const std::string xml =
      search.slicerPresetsXml.empty() ? defaultSlicerPresetsXml() : search.slicerPresetsXml;
  if (!xml.empty() && fs::is_regular_file(xml))
    for (const Preset& p : readSlicerPresetsXml(xml)) names.push_back(p.name);
  return names;
}

Preset findPreset(const std::string& nameOrPath, const PresetSearch& search) {
  const fs::path asPath(nameOrPath);
  const std::string ext = lower(asPath.extension().string());
  if (ext == ".json" || ext == ".vp") {
    if (!fs::is_regular_file(asPath)) throw Error(cat("preset file '", nameOrPath, "' does not exist"));
    return ext == ".vp" ? readSlicerVp(nameOrPath) : readPresetJson(nameOrPath);
  }
  const std::string dir = search.builtinDir.empty() ? defaultBuiltinPresetDir() : search.builtinDir;
  const fs::path builtin = fs::path(dir) / (nameOrPath + ".json");
  if (fs::is_regular_file(builtin)) return readPresetJson(builtin.string());
  const std::string xml =
      search.slicerPresetsXml.empty() ? defaultSlicerPresetsXml() : search.slicerPresetsXml;
  std::vector<std::string> available;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") available.push_back(e.path().stem().string());
  std::sort(available.begin(), available.end());
  if (!xml.empty() && fs::is_regular_file(xml)) {
    std::vector<std::string> skipped;
    const std::vector<Preset> slicer = readSlicerPresetsXml(xml, &skipped);
    for (const Preset& p : slicer)
      if (p.name == nameOrPath) return p;
    for (const Preset& p : slicer)
      if (lower(p.name) == lower(nameOrPath)) return p;
    for (const std::string& s : skipped)
      if (lower(s.substr(0, s.find(':'))) == lower(nameOrPath))
        throw Error(cat("preset '", nameOrPath, "' in ", xml, " cannot be used: ", s));
    for (const Preset& p : slicer) available.push_back(p.name);
  }
  std::string list;
  for (const std::string& a : available) list += (list.empty() ? "" : ", ") + a;
  throw Error(cat("preset '", nameOrPath, "' not found; available: ", list.empty() ? "none" : list,
                  xml.empty()
                      ? " (3D Slicer's presets.xml was not found: set LAO_SLICER_PRESETS or pass its path)"
                      : ""));
}

} // namespace lao
