#pragma once
// How the `lao` commands declare and check their options, on CLI11: the help layout, the validators of the
// options that are not LAO parameters, the option groups several commands share and the set-up they give.
// The LAO parameters among them (--radius, --offset, --rays, --clip, --clip-mode) come from the field table
// (ParameterTable.h): its help describes them and its ranges check them, once the preset and --params are
// merged, naming the option.
#include "CliSupport.h"
#include "LAOCore/ParameterTable.h"
#include "LAOCore/Phantom.h"
#include "LAOIO/VolumeIO.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lao::cli {

// "usage: lao NAME ARGS [options]", the command's description, then its options by group with their
// help wrapped under one another.
class HelpFormatter : public CLI::Formatter {
public:
  HelpFormatter(std::string args, std::string about) : args_(std::move(args)), about_(std::move(about)) {}
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override;
  std::string make_option(const CLI::Option* opt, bool positional) const override;
  const std::string& args() const { return args_; } // "<input> -o lao.nrrd"

private:
  std::string args_, about_;
};

// A subcommand of `app` with its help layout (args: the synopsis after the name; about: the description).
CLI::App* addCommand(CLI::App& app, const std::string& name, const std::string& summary,
                     const std::string& args, const std::string& about);
// After its options: the help flag (listed last) and what the command runs once parsed (extras refused).
void setRun(CLI::App& command, std::function<void()> run);

// Validators. A failure reads "VALUE: expected ..."; CLI11 puts the option name in front, and
// parseErrorLine() makes it the one line "OPTION VALUE: expected ...".
CLI::Validator numberIn(const Range& r, bool integer = false); // a number (an integer) in r
CLI::Validator oneOf(std::vector<std::string> names);
CLI::Validator
validatorOf(std::function<void(const std::string&)> parse); // parse throws lao::Error "VALUE: ..."
std::string orList(const std::vector<std::string>& names);  // "a, b or c"
// --size WxH and --background R,G,B (render): one parser each, for the validator and for the command.
inline const Range kImageSide{1, 16384};                           // pixels, W and H
inline const Range kPhantomSide{kPhantomMinSide, kPhantomMaxSide}; // voxels along each axis
glm::ivec2 parseSize(const std::string& s);
glm::ivec3 parsePhantomSize(const std::string& s); // N or WxHxD (lao phantom --size)
glm::dvec3 parseColor(const std::string& s);       // each component in [0, 1]
// `o` checked by numberIn(r, integer); its help gains the range and the default.
CLI::Option* ranged(CLI::Option* o, const Range& r, bool integer, const std::string& defaultText);

// The text of a CLI11 parse error as one line naming the option, the bad value and what is expected.
std::string parseErrorLine(const CLI::ParseError& e);
// Unknown options and surplus arguments (the commands allow extras so that this, not CLI11, words them).
void rejectExtras(const CLI::App& command);

// The field table's rows as options (ParameterTable.h): the text given, by key ("radius" -> "6"), parsed
// into Settings once the preset is merged and checked against the row's range under the option's name.
using FieldTexts = std::map<std::string, std::string>;
void addFieldOption(CLI::App& app, const ParameterField& f, FieldTexts& texts);
// Every row of `group` with an option that `frontEnd` offers.
void addFieldOptions(CLI::App& app, FieldGroup group, FieldTexts& texts, FrontEnd frontEnd = kCLI);
void applyFieldOptions(const FieldTexts& texts, Settings& s); // throws lao::Error naming the option

// <input> and how it is read (info, compute, render).
struct InputOptions {
  std::vector<std::string> inputs;
  std::string series;
  bool resample = false;
  FieldTexts fields; // --slice-subdivision, --max-memory
  std::size_t maxMemoryBytes() const {
    Settings s;
    applyFieldOptions(fields, s);
    return s.memoryLimitBytes();
  }
  int sliceSubdivision() const {
    Settings s;
    applyFieldOptions(fields, s);
    return s.sliceSubdivision;
  }
};
void addInputOptions(CLI::App& app, InputOptions& o);
// What a command's run costs per voxel of the input in all: the volume, the LAO pass, the light and the
// renderer's tables (the reader adds its float copy for non-int16 files itself). Measured peak RSS on a
// 256^3 phantom (BENCHMARKS.md, "Memory per voxel"), the larger of the CPU and GL engines, rounded up;
// --lod auto: the phases' largest (CT and pyramid while packing) plus the atlases.
struct CommandCost {
  const char* what;
  double bytesPerVoxel;
  double fixedBytes = 0; // beyond the voxels: the packed atlases (--lod auto)
};
// Exactly one input; refuses it from its header when cost x voxels is over --max-memory; prints the
// reader's warnings.
LoadedVolume load(const InputOptions& o, const CommandCost& cost);

// The one input as a volume read slab by slab (never held whole), when it can be read so (raw NRRD,
// MetaImage, a regular DICOM series slice by slice) and no slice subdivision applies; null otherwise, and the
// caller loads it whole. --verbose says which, and why not. The budget is checked as load() checks it, from
// the header.
std::shared_ptr<const VolumeSource> streamedInput(const InputOptions& o, const CommandCost& cost,
                                                  bool verbose);

// The preset, the LAO parameters given as options, the LOD and the engine (info, compute, render).
struct LAOOptions {
  std::string preset = "ct-bone", params, slicerPresets;
  FieldTexts fields; // LAO, multiresolution and engine rows set by their own option
  std::string rays;  // FAMILY[:LEVEL]
  std::vector<std::string> clips;
  std::vector<std::string> clipsFrom; // --clip-from: the planes a move to --clip's starts from
  int progressive = 0, threads = 0;
  bool verbose = false;
  // --lod auto, or --budget without --lod (the CLI's shorthand), and the budget given (or the default).
  bool packed() const;
  double budgetMB() const;
};
// --preset (lao and lao-viewer), in the help group `group`.
CLI::Option* addPresetOption(CLI::App& app, std::string& preset, const std::string& group);
void addLAOOptions(CLI::App& app, LAOOptions& o);
// The preset (its "settings" section too), --params and the options merged and checked (the field table's
// ranges, naming the option).
Setup makeSetup(const LAOOptions& o, const Geometry& g);

} // namespace lao::cli
