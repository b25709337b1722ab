#include "Options.h"

#include "LAOCore/AttributeMap.h"
#include "LAOCore/Error.h"
#include "LAOCore/TransferFunction.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

namespace lao::cli {

namespace {
constexpr std::size_t kWidth = 110, kColumn = 32; // help: line width, column of the option texts
const Range kThreads{1, 1024}, kDirections{1, 100000}, kContrast{0, 1}, kFraction{0, 1};
const char* const kSides = "anterior, posterior, left, right, superior or inferior";

// Words of `text` filled to kWidth, continuation lines at `indent`; a range ("[0, 0.999 x radius]") is one
// word.
std::string wrap(const std::string& text, std::size_t indent) {
  std::istringstream in(text);
  std::vector<std::string> words;
  bool inRange = false;
  for (std::string w; in >> w;) {
    if (inRange)
      words.back() += " " + w;
    else
      words.push_back(w);
    const bool opens = w.size() > 2 && (w[0] == '[' || w[0] == '(') &&
                       (std::isdigit(static_cast<unsigned char>(w[1])) || w[1] == '-') && w.back() == ',';
    inRange = (inRange || opens) && w.find_first_of("])") == std::string::npos;
  }
  std::string out;
  std::size_t col = indent;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0 && col + 1 + words[i].size() > kWidth) {
      out += "\n" + std::string(indent, ' ');
      col = indent;
    } else if (i > 0) {
      out += ' ';
      ++col;
    }
    out += words[i];
    col += words[i].size();
  }
  return out;
}

std::optional<double> asNumber(const std::string& s) {
  try {
    return parseDouble(s, "");
  } catch (const Error&) {
    return std::nullopt;
  }
}
std::optional<int> asInteger(const std::string& s) {
  try {
    return parseInt(s, "");
  } catch (const Error&) {
    return std::nullopt;
  }
}

// --rays FAMILY[:LEVEL] and --clip SPEC: one parser each, for the validator and for makeSetup().
struct RaysSpec {
  std::string family;
  int level = 0;
};
RaysSpec parseRays(const std::string& s) {
  const ParameterField& family = parameterField("rayFamily");
  const auto colon = s.find(':');
  RaysSpec r{s.substr(0, colon)};
  if (enumIndex(family, r.family) < 0) throw Error(cat("'", r.family, "': expected ", enumChoices(family)));
  if (colon != std::string::npos) {
    const auto level = asInteger(s.substr(colon + 1));
    if (!level) throw Error(cat("'", s, "': LEVEL '", s.substr(colon + 1), "': expected an integer"));
    r.level = *level;
  }
  return r;
}

struct ClipSpec {
  std::vector<double> plane; // ox,oy,oz,nx,ny,nz, or empty when `side` is set
  int axis = 0;
  double sign = 1.0, fraction = 0.0;
};
ClipSpec parseClipSpec(const std::string& spec) {
  ClipSpec c;
  const auto colon = spec.find(':');
  if (colon == std::string::npos) {
    std::stringstream in(spec);
    for (std::string tok; std::getline(in, tok, ',');) {
      const auto v = asNumber(tok);
      if (!v) throw Error(cat("'", spec, "': '", tok, "' is not a number"));
      c.plane.push_back(*v);
    }
    if (c.plane.size() != 6)
      throw Error(cat("'", spec, "': expected 6 comma-separated numbers ox,oy,oz,nx,ny,nz or SIDE:FRACTION"));
    return c;
  }
  // The side names an axis direction (LPS: +x left, +y posterior, +z superior).
  const std::string side = spec.substr(0, colon);
  const char* const names[] = {"right", "left", "anterior", "posterior", "inferior", "superior"};
  const auto it = std::find(std::begin(names), std::end(names), side);
  if (it == std::end(names)) throw Error(cat("'", spec, "': side '", side, "' is not ", kSides));
  c.axis = static_cast<int>(it - std::begin(names)) / 2;
  c.sign = (it - std::begin(names)) % 2 ? 1.0 : -1.0;
  const auto f = asNumber(spec.substr(colon + 1));
  if (!f || !kFraction.contains(*f))
    throw Error(
        cat("'", spec, "': FRACTION '", spec.substr(colon + 1), "': expected a value in ", kFraction.text()));
  c.fraction = *f;
  return c;
}

ClipPlane clipPlane(const std::string& spec, const Geometry& g) {
  const ClipSpec c = parseClipSpec(spec);
  if (!c.plane.empty()) return {{c.plane[0], c.plane[1], c.plane[2]}, {c.plane[3], c.plane[4], c.plane[5]}};
  glm::dvec3 lo(1e300), hi(-1e300); // bounding box in LPS
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p = g.indexToPhysical(
        glm::dvec3((k & 1) ? g.dims.x - 1 : 0, (k & 2) ? g.dims.y - 1 : 0, (k & 4) ? g.dims.z - 1 : 0));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const int a = c.axis;
  ClipPlane p;
  p.origin = 0.5 * (lo + hi);
  p.origin[a] = c.sign > 0 ? hi[a] - c.fraction * (hi[a] - lo[a]) : lo[a] + c.fraction * (hi[a] - lo[a]);
  p.normal = glm::dvec3(0.0);
  p.normal[a] = -c.sign; // keep the part away from the removed side
  return p;
}

std::string metavar(const ParameterField& f) {
  if (f.kind() == FieldKind::Enum) {
    std::string s;
    for (int i = 0; i < std::get<EnumRef>(f.slot).count; ++i)
      s += cat(i ? "|" : "", std::get<EnumRef>(f.slot).names[i]);
    return s;
  }
  std::string s = f.kind() == FieldKind::Int ? "N" : *f.unit ? f.unit : "X";
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return f.special.name ? cat(s, "|", f.special.name) : s;
}

// The syntax of a table field's option text (its range is the table's, checked after the merge).
CLI::Validator fieldSyntax(const ParameterField& f) {
  if (f.kind() == FieldKind::Enum) {
    std::vector<std::string> names;
    for (int i = 0; i < std::get<EnumRef>(f.slot).count; ++i)
      names.push_back(std::get<EnumRef>(f.slot).names[i]);
    return oneOf(names);
  }
  const CLI::Validator number = numberIn(Range{}, f.kind() == FieldKind::Int);
  if (!f.special.name) return number;
  const std::string name = f.special.name;
  return CLI::Validator(
      [number, name, f](std::string& s) -> std::string {
        if (s == name) return "";
        std::string t = s;
        const std::string why = number(t);
        return why.empty() ? why : cat(s, ": expected a value in ", rangeText(f));
      },
      "");
}

// A table field's value after the merge, under the option that set it: "--radius -2: expected a value in
// [0.001, 10000] mm".
void checkFieldOption(const ParameterField& f, const Settings& l, const std::string& option,
                      const std::string& given) {
  if (const auto pr = rangeProblem(f, l))
    throw Error(cat(option, " ", given, ": expected ", f.kind() == FieldKind::Enum ? "" : "a value in ",
                    pr->expected, *f.unit ? cat(" ", f.unit) : ""));
}

const char* helpGroup(FieldGroup g) {
  switch (g) {
  case FieldGroup::LAO:
    return "LAO";
  case FieldGroup::Input:
    return "input";
  case FieldGroup::Render:
    return "render";
  default:
    return "engine";
  }
}
} // namespace

// A Bool row's option is a flag ("--no-jitter" sets 0, "--jitter" 1); the others take the row's text.
void addFieldOption(CLI::App& app, const ParameterField& f, FieldTexts& texts) {
  const std::string key = f.key, option = f.cli;
  const std::string defaultText = f.isLAO() ? ": the preset's" : cat(" ", formatField(f, Settings{}));
  if (f.kind() == FieldKind::Bool) {
    const bool negated = option.rfind("--no-", 0) == 0;
    app.add_flag_callback(
           option, [&texts, key, negated] { texts[key] = negated ? "0" : "1"; },
           cat(negated ? "turn off " : "turn on ", f.key, ": ", f.help, " (default ",
               formatField(f, Settings{}) == "1" ? "on" : "off", ")"))
        ->group(helpGroup(f.group));
    return;
  }
  app.add_option_function<std::string>(
         option, [&texts, key](const std::string& v) { texts[key] = v; },
         cat(f.help, f.kind() == FieldKind::Enum ? "" : "; " + rangeText(f), " (default", defaultText, ")"))
      ->type_name(metavar(f))
      ->check(fieldSyntax(f))
      ->group(helpGroup(f.group));
}

void addFieldOptions(CLI::App& app, FieldGroup group, FieldTexts& texts, FrontEnd frontEnd) {
  for (const ParameterField& f : parameterFields())
    if (f.cli && f.group == group && f.offeredBy(frontEnd)) addFieldOption(app, f, texts);
}

void applyFieldOptions(const FieldTexts& texts, Settings& s) {
  for (const auto& [key, text] : texts) parseField(parameterField(key), s, text);
  for (const auto& [key, text] : texts)
    checkFieldOption(parameterField(key), s, parameterField(key).cli, text);
}

namespace {} // namespace

std::string orList(const std::vector<std::string>& names) { // "a, b or c"
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

CLI::Validator validatorOf(std::function<void(const std::string&)> parse) {
  return CLI::Validator(
      [parse](std::string& s) -> std::string {
        try {
          parse(s);
        } catch (const Error& e) {
          return e.what();
        }
        return "";
      },
      "");
}

glm::ivec2 parseSize(const std::string& s) {
  const auto x = s.find('x');
  const auto w = asInteger(s.substr(0, x)),
             h = x == std::string::npos ? std::nullopt : asInteger(s.substr(x + 1));
  if (!w || !h) throw Error(cat("'", s, "': expected WxH, e.g. 512x512"));
  if (!kImageSide.contains(*w) || !kImageSide.contains(*h))
    throw Error(cat(s, ": expected W and H in ", kImageSide.text(), " pixels"));
  return {*w, *h};
}

glm::ivec3 parsePhantomSize(const std::string& s) {
  std::vector<std::optional<int>> v;
  std::stringstream in(s);
  for (std::string tok; std::getline(in, tok, 'x');) v.push_back(asInteger(tok));
  if (v.size() == 1) v.assign(3, v[0]);
  const std::string expected = cat("expected N or WxHxD, each in ", kPhantomSide.text(), " voxels");
  if (v.size() != 3 || s.back() == 'x') throw Error(cat("--size '", s, "': ", expected));
  glm::ivec3 d;
  for (int a = 0; a < 3; ++a) {
    if (!v[a] || !kPhantomSide.contains(*v[a])) throw Error(cat("--size '", s, "': ", expected));
    d[a] = *v[a];
  }
  return d;
}

glm::dvec3 parseColor(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string tok; std::getline(in, tok, ',');) {
    const auto d = asNumber(tok);
    if (!d || !kFraction.contains(*d))
      throw Error(cat("'", s, "': expected R,G,B with each in ", kFraction.text()));
    v.push_back(*d);
  }
  if (v.size() != 3) throw Error(cat("'", s, "': expected R,G,B with each in ", kFraction.text()));
  return {v[0], v[1], v[2]};
}

// ---- help and errors ---------------------------------------------------------------------------------

std::string HelpFormatter::make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const {
  const std::string program = app->get_parent() ? "lao " + app->get_name() : app->get_name(); // or lao-viewer
  std::string out =
      cat("usage: ", program, args_.empty() ? "" : " " + args_, " [options]\n\n", wrap(about_, 0), "\n");
  for (const std::string& group : app->get_groups()) { // in the order the options were declared
    const auto opts = app->get_options([&](const CLI::Option* o) { return o->get_group() == group; });
    if (opts.empty()) continue;
    out += "\n" + group + ":\n";
    for (const CLI::Option* o : opts) out += make_option(o, o->get_positional());
  }
  return out;
}

std::string HelpFormatter::make_option(const CLI::Option* opt, bool positional) const {
  std::string left = positional ? "  <" + opt->get_name() + ">"
                                : "  " + make_option_name(opt, false) + make_option_opts(opt);
  left = left.size() + 2 > kColumn ? left + "\n" + std::string(kColumn, ' ')
                                   : left + std::string(kColumn - left.size(), ' ');
  return left + wrap(opt->get_description(), kColumn) + "\n";
}

CLI::App* addCommand(CLI::App& app, const std::string& name, const std::string& summary,
                     const std::string& args, const std::string& about) {
  CLI::App* sub = app.add_subcommand(name, summary);
  sub->formatter(std::make_shared<HelpFormatter>(args, about));
  sub->allow_extras(); // rejectExtras() words them
  sub->set_help_flag();
  return sub;
}

void setRun(CLI::App& command, std::function<void()> run) {
  command.set_help_flag("-h,--help", "show this help")->group("other");
  command.callback([&command, run = std::move(run)] {
    rejectExtras(command);
    run();
  });
}

CLI::Validator numberIn(const Range& r, bool integer) {
  return CLI::Validator(
      [r, integer](std::string& s) -> std::string {
        const std::optional<double> v = integer ? std::optional<double>(asInteger(s)) : asNumber(s);
        if (!v) return cat("'", s, "': expected ", integer ? "an integer" : "a number");
        if (!r.contains(*v)) return cat(s, ": expected a value in ", r.text());
        s = integer ? std::to_string(static_cast<int>(*v))
                    : formatDouble(*v); // a form CLI11 converts exactly
        return "";
      },
      "");
}

CLI::Validator oneOf(std::vector<std::string> names) {
  return CLI::Validator(
      [names](std::string& s) -> std::string {
        return std::find(names.begin(), names.end(), s) != names.end()
                   ? ""
                   : cat("'", s, "': expected ", orList(names));
      },
      "");
}

CLI::Option* ranged(CLI::Option* o, const Range& r, bool integer, const std::string& defaultText) {
  o->check(numberIn(r, integer));
  return o->description(
      cat(o->get_description(), "; ", r.text(), defaultText.empty() ? "" : " (default " + defaultText + ")"));
}

std::string parseErrorLine(const CLI::ParseError& e) {
  std::string m = e.what();
  if (dynamic_cast<const CLI::ValidationError*>(&e)) { // "--size: '10': expected WxH" (our validators' text)
    const auto colon = m.find(": ");
    if (colon != std::string::npos) m.replace(colon, 2, " ");
    return m;
  }
  std::smatch g;
  if (std::regex_match(m, g, std::regex(R"((\S+): At Most 1 required but received (\d+))")))
    return cat("option ", g[1].str(), " given ", g[2].str(), " times: expected once");
  if (std::regex_match(m, g, std::regex(R"((\S+): \d+ required (.+) missing)")))
    return cat("option ", g[1].str(), " needs a value ", g[2].str());
  if (std::regex_match(m, g, std::regex(R"((\S+) was given a disallowed flag override)")))
    return cat("option ", g[1].str(), " takes no value");
  return m;
}

void rejectExtras(const CLI::App& command) {
  const std::vector<std::string> extra = command.remaining();
  if (extra.empty()) return;
  const std::string& a = extra.front();
  const std::string program = command.get_parent() ? "lao " + command.get_name() : command.get_name();
  if (a.size() > 1 && a[0] == '-' && !asNumber(a))
    throw Error(cat("unknown option '", a.substr(0, a.find('=')), "' (see ", program, " --help)"));
  throw Error(cat("unexpected argument '", a, "' (see ", program, " --help)"));
}

// ---- option groups -------------------------------------------------------------------------------------

void addInputOptions(CLI::App& app, InputOptions& o) {
  app.add_option("input", o.inputs,
                 "a DICOM folder (or one of its files) or a .nrrd, .nhdr, .mha, .mhd, .nii or .nii.gz volume")
      ->group("arguments");
  app.add_option("--series", o.series, "DICOM series to read (default: the CT series with most slices)")
      ->type_name("UID")
      ->group("input");
  app.add_flag("--resample", o.resample,
               "resample tilted or irregularly spaced series onto a regular grid instead of refusing")
      ->group("input");
  addFieldOptions(app, FieldGroup::Input, o.fields);
}

namespace {
ReadOptions readOptionsFor(const InputOptions& o, const CommandCost& cost) {
  ReadOptions r;
  r.seriesUid = o.series;
  r.resample = o.resample;
  r.maxBytes = o.maxMemoryBytes();
  r.bytesPerVoxel = cost.bytesPerVoxel;
  r.fixedBytes = static_cast<std::size_t>(cost.fixedBytes);
  r.cost =
      cat("for ", cost.what, " (about ", cost.bytesPerVoxel, " bytes a voxel",
          cost.fixedBytes > 0 ? cat(" + ", std::lround(cost.fixedBytes / 1048576.0), " MiB of atlases") : "",
          ")");
  r.limitName = "--max-memory";
  r.sliceSubdivision = o.sliceSubdivision();
  return r;
}
} // namespace

LoadedVolume load(const InputOptions& o, const CommandCost& cost) {
  if (o.inputs.size() != 1)
    throw Error(cat("expected exactly one input (DICOM folder or volume file), got ", o.inputs.size()));
  const ReadOptions r = readOptionsFor(o, cost);
  LoadedVolume v = readVolume(o.inputs[0], r);
  for (const std::string& w : v.warnings) std::cerr << "lao: warning: " << w << "\n";
  for (const std::string& n : v.notes) std::cerr << "lao: " << n << "\n";
  return v;
}

std::shared_ptr<const VolumeSource> streamedInput(const InputOptions& o, const CommandCost& cost,
                                                  bool verbose) {
  if (o.inputs.size() != 1 || !std::filesystem::exists(o.inputs[0])) return nullptr;
  const std::string& path = o.inputs[0];
  std::string why;
  std::vector<std::string> warnings;
  std::shared_ptr<const VolumeSource> source = openVolumeSource(path, &why, o.series, &warnings);
  if (source && sliceSubdivision(source->geometry(), o.sliceSubdivision()) > 1) {
    why = "its slices are subdivided (--slice-subdivision 1 keeps them)";
    source.reset();
  }
  if (source) checkReadBudget(source->geometry(), readOptionsFor(o, cost), cat("'", path, "'"));
  if (source) // (read whole, load() prints them)
    for (const std::string& w : warnings) std::cerr << "lao: warning: " << w << "\n";
  if (verbose)
    std::cerr << (source ? cat("lao: reading ", path, " slab by slab\n")
                         : cat("lao: reading ", path, " whole, not slab by slab: ", why, "\n"));
  return source;
}

CLI::Option* addPresetOption(CLI::App& app, std::string& preset, const std::string& group) {
  return app
      .add_option("--preset", preset,
                  "preset: built-in name, 3D Slicer preset name (CT-AAA...), .json or .vp (default ct-bone)")
      ->type_name("NAME|FILE")
      ->group(group);
}

namespace {
// A repeatable clip-plane SPEC option (--clip, --clip-from), checked by parseClipSpec.
void addClipSpecs(CLI::App& app, const char* name, std::vector<std::string>& specs, const std::string& help) {
  app.add_option(name, specs, help)
      ->type_name("SPEC")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false)
      ->check(validatorOf(parseClipSpec))
      ->group("LAO");
}
} // namespace

void addLAOOptions(CLI::App& app, LAOOptions& o) {
  addPresetOption(app, o.preset, "LAO");
  app.add_option("--params", o.params, "JSON parameter file; its sections override the preset's")
      ->type_name("FILE")
      ->group("LAO");
  app.add_option("--slicer-presets", o.slicerPresets, "3D Slicer presets.xml to look preset names up in")
      ->type_name("FILE")
      ->group("LAO");
  // The LAO parameters with an option, in the table's order; --rays sets two fields, --clip a list.
  for (const ParameterField& f : parameterFields()) {
    if (!f.cli || !f.isLAO()) continue;
    const std::string option = f.cli;
    if (option == "--rays") {
      if (f.kind() != FieldKind::Enum) continue; // the LEVEL part (subdivision): described with the family
      const ParameterField& level = parameterField("subdivision");
      app.add_option("--rays", o.rays,
                     cat(f.help, ", ", enumChoices(f), "; LEVEL: ", level.help, ", ", rangeText(level),
                         " (0 when only FAMILY is given; default: the preset's)"))
          ->type_name("FAMILY[:LEVEL]")
          ->check(validatorOf(parseRays))
          ->group("LAO");
    } else if (option == "--clip") {
      addClipSpecs(app, "--clip", o.clips,
                   cat("clip plane (repeatable; added to the preset's): 'ox,oy,oz,nx,ny,nz' with a normal "
                       "length in ",
                       f.range.text(), ", or 'SIDE:FRACTION' removing FRACTION in ", kFraction.text(),
                       " of the volume from SIDE (", kSides, "); ", f.help));
      addClipSpecs(app, "--clip-from", o.clipsFrom,
                   "clip plane (repeatable, as --clip) the light is made for first; then the planes move to "
                   "the preset's and --clip's and only the region the move reaches is re-lit, timed on its "
                   "own line (a measure of a plane move)");
    } else {
      addFieldOption(app, f, o.fields);
    }
  }
  addFieldOptions(app, FieldGroup::LOD, o.fields);
  addFieldOptions(app, FieldGroup::Engine, o.fields);
  ranged(
      app.add_option("--progressive", o.progressive,
                     "stop after the first N ray directions (Eq. 9: a usable partial result); works on every "
                     "engine, --lod full or auto"),
      kDirections, true, "all directions")
      ->type_name("N")
      ->group("engine");
  ranged(app.add_option("--threads", o.threads, "worker threads of the CPU engine"), kThreads, true,
         "all cores")
      ->type_name("N")
      ->group("engine");
  app.add_flag("--verbose", o.verbose, "timing lines for each stage")->group("engine");
}

bool LAOOptions::packed() const {
  const auto lod = fields.find("multiresolution");
  return lod != fields.end() ? lod->second == "auto" : fields.count("multiresolutionBudgetMB") > 0;
}

double LAOOptions::budgetMB() const {
  const auto b = fields.find("multiresolutionBudgetMB");
  return b != fields.end() ? parseDouble(b->second, "--budget") : Settings().lodBudgetMB;
}

Setup makeSetup(const LAOOptions& o, const Geometry& g) {
  Setup s;
  PresetSearch search;
  search.slicerPresetsXml = o.slicerPresets;
  s.preset = findPreset(o.preset, search);
  if (!o.params.empty()) {
    const Preset p = readPresetJson(o.params);
    if (p.hasVolumeProperty) s.preset.volumeProperty = p.volumeProperty;
    if (p.hasLao) s.preset.lao = p.lao;
  }
  // The options override the preset's fields; the table's ranges check them once all are set.
  Settings& st = s.settings;
  if (s.preset.hasSettings) st = s.preset.settings;
  st.lao = s.preset.lao;
  const auto given = [&](const char* key) { return o.fields.count(key) > 0; };
  // --budget alone means --lod auto (the CLI's shorthand); its combinations worded as options.
  if (given("multiresolutionBudgetMB") && !given("multiresolution")) st.lodMode = LODMode::Auto;
  for (const auto& [key, text] : o.fields) parseField(parameterField(key), st, text);
  if (!o.rays.empty()) {
    const RaysSpec r = parseRays(o.rays);
    st.lao.rayFamily = parseRayFamily(r.family);
    st.lao.subdivision = r.level;
  }
  const std::size_t presetPlanes = st.lao.clipPlanes.size();
  for (const std::string& c : o.clips) st.lao.clipPlanes.push_back(clipPlane(c, g));
  for (const auto& [key, text] : o.fields)
    checkFieldOption(parameterField(key), st, parameterField(key).cli, text);
  if (!o.rays.empty())
    checkFieldOption(parameterField("subdivision"), st, "--rays level", std::to_string(st.lao.subdivision));
  if (const auto pr = rangeProblem(parameterField("clipPlanes"), st);
      pr && pr->element >= static_cast<int>(presetPlanes))
    throw Error(cat("--clip '", o.clips[pr->element - presetPlanes], "': expected ", pr->expected));
  if (!o.clipsFrom.empty()) {
    Settings from = st;
    from.lao.clipPlanes.resize(presetPlanes);
    for (const std::string& c : o.clipsFrom) from.lao.clipPlanes.push_back(clipPlane(c, g));
    if (const auto pr = rangeProblem(parameterField("clipPlanes"), from);
        pr && pr->element >= static_cast<int>(presetPlanes))
      throw Error(
          cat("--clip-from '", o.clipsFrom[pr->element - presetPlanes], "': expected ", pr->expected));
    s.clipFrom = from.lao.clipPlanes;
  }
  if (given("multiresolutionBudgetMB") && st.lodMode != LODMode::Auto)
    throw Error("--budget needs --lod auto");
  if (given("lightLOD") && st.lightLOD >= 0.0) {
    if (st.lodMode != LODMode::Auto) throw Error("--light-lod needs --lod auto");
    if (st.engine == Engine::GL)
      throw Error("--light-lod runs on the CPU engine only: use --backend cpu or auto, or leave it off");
  }
  st.validate();
  s.preset.lao = st.lao;

  if (o.threads) s.threads = static_cast<unsigned>(o.threads);
  s.engine = st.engine;
  s.progressive = o.progressive;
  s.verbose = o.verbose;
  s.lod = st.lod();
  return s;
}

} // namespace lao::cli
