// `lao`: Local Ambient Occlusion for CT volume rendering, from the command line.
#include "CliSupport.h"
#include "Commands.h"
#include "Error.h"

#include <cstring>
#include <exception>
#include <iostream>

namespace {
const char* kUsage = R"(usage: lao <command> [options]

Local Ambient Occlusion (Hernell, Ljung & Ynnerman 2010) for CT volume rendering.

commands:
  info <input>                   series, geometry and HU range of a DICOM folder or volume file
  compute <input> -o lao.nrrd    compute the LAO incident-light volume (RGB NRRD, opens in 3D Slicer)
  render <input> -o image.png    render the CT with LAO shading to a PNG
  presets                        list the presets (built-in and 3D Slicer's)
  phantom -o phantom.nrrd        write a synthetic head-like CT (for machines without data)
  compare a.png b.png            PSNR and largest difference of two images

<input> is a DICOM folder (or one of its files) or an .nrrd/.nhdr/.mha/.mhd/.nii/.nii.gz volume.
Run 'lao <command> --help' for the options of a command.
)";
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "info") return lao::cli::runInfo(args);
    if (command == "compute") return lao::cli::runCompute(args);
    if (command == "render") return lao::cli::runRender(args);
    if (command == "presets") return lao::cli::runPresets(args);
    if (command == "phantom") return lao::cli::runPhantom(args);
    if (command == "compare") return lao::cli::runCompare(args);
    std::cerr << "lao: error: unknown command '" << command
              << "' (expected info, compute, render, presets, phantom or compare)\n";
    return 2;
  } catch (const lao::EnvironmentError& e) { // the machine lacks something: exit 2
    std::cerr << (lao::cli::progressLineOpen() ? "\n" : "") << "lao: error: " << e.what() << "\n";
    return 2;
  } catch (const lao::Error& e) { // bad input: exit 1
    std::cerr << (lao::cli::progressLineOpen() ? "\n" : "") << "lao: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << (lao::cli::progressLineOpen() ? "\n" : "") << "lao: internal error: " << e.what() << "\n";
    return 3;
  }
}
