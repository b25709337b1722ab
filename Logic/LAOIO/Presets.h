#pragma once
// Presets: a main TF (VolumeProperty) plus LAO settings (emission, absorption, radius...). Sources:
//  - LAO's own JSON files (Resources/Presets/*.json, or any path given), the same form as `--params`;
//  - 3D Slicer's presets.xml (VolumeProperty entries) and single .vp files, so a Slicer preset name such as
//    "CT-AAA" means what a Slicer user expects. Those carry no LAO settings: LAO defaults apply.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Settings.h"
#include "LAOCore/VolumeProperty.h"

#include <string>
#include <vector>

namespace lao {

struct Preset {
  std::string name;
  std::string description;
  std::string source; // file it came from
  VolumeProperty volumeProperty;
  LAOParameters lao;
  bool hasVolumeProperty = false; // the source defined a main TF (JSON files may hold only "lao")
  bool hasLao = false;            // the source defined LAO settings (Slicer's formats never do)
  // The "settings" section: the rows beyond the LAO parameters (multiresolution, engine, rendering); its
  // `lao` member is not used (the "lao" section is `lao` above).
  Settings settings;
  bool hasSettings = false;
};

// JSON form (versioned: "format": "lao-preset", "version": 1). Missing sections keep defaults, so a
// parameter file may hold only "lao". Errors name the file, the JSON path and the value.
Preset readPresetJson(const std::string& path);
Preset presetFromJsonText(const std::string& text, const std::string& source);
std::string presetToJsonText(const Preset& p);
void writePresetJson(const Preset& p, const std::string& path); // atomic

// Slicer formats. Entries of presets.xml that cannot be read are reported in `skipped` (name: reason).
std::vector<Preset> readSlicerPresetsXml(const std::string& path,
                                         std::vector<std::string>* skipped = nullptr);
Preset readSlicerVp(const std::string& path);

// Resolves a preset by name or path: an existing .json/.vp path; a built-in name (file stem in the
// built-in folder, e.g. "ct-bone"); then a Slicer presets.xml entry name (exact, then case-insensitive).
struct PresetSearch {
  std::string builtinDir;       // "" = default (LAO_PRESETS_DIR env, install dir, source tree)
  std::string slicerPresetsXml; // "" = LAO_SLICER_PRESETS env, then known locations
};
Preset findPreset(const std::string& nameOrPath, const PresetSearch& search = {});
std::vector<std::string> listPresetNames(const PresetSearch& search = {}); // built-ins, then Slicer's
std::string defaultBuiltinPresetDir();
std::string defaultSlicerPresetsXml(); // "" when none is found

} // namespace lao
