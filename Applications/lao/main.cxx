// `lao`: Local Ambient Occlusion for CT volume rendering, from the command line (CLI11 subcommands).
#include "CliSupport.h"
#include "Commands.h"
#include "LAOCore/Error.h"
#include "Options.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

namespace {
// The command list, from the commands' own declarations.
std::string usage(const CLI::App& app) {
  std::string s = "usage: lao <command> [options]\n\n" + app.get_description() + "\n\ncommands:\n";
  for (const CLI::App* c : app.get_subcommands({})) {
    const auto f = std::dynamic_pointer_cast<lao::cli::HelpFormatter>(c->get_formatter());
    std::string left = "  " + c->get_name() + (f && !f->args().empty() ? " " + f->args() : "");
    left.resize(std::max<std::size_t>(left.size() + 1, 33), ' ');
    s += left + c->get_description() + "\n";
  }
  return s + "\n<input> is a DICOM folder (or one of its files) or an .nrrd/.nhdr/.mha/.mhd/.nii/.nii.gz "
             "volume.\n"
             "Run 'lao <command> --help' for the options of a command.\n";
}

int fail(const std::string& message, int status) {
  std::cerr << (lao::cli::progressLineOpen() ? "\n" : "") << "lao: " << message << "\n";
  return status;
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app("Local Ambient Occlusion (Hernell, Ljung & Ynnerman 2010) for CT volume rendering.", "lao");
  app.set_help_flag(); // `lao --help` is usage() below; each command has its own --help
  app.require_subcommand(1);
  lao::cli::addCommands(app);

  const std::string first = argc < 2 ? "" : argv[1];
  if (argc < 2 || first == "--help" || first == "-h") {
    std::cout << usage(app);
    return argc < 2 ? 2 : 0;
  }
  const auto commands = app.get_subcommands({});
  const auto command =
      std::find_if(commands.begin(), commands.end(), [&](CLI::App* c) { return c->get_name() == first; });
  if (command == commands.end())
    return fail("error: unknown command '" + first +
                    "' (expected info, compute, render, presets, phantom, convert or compare)",
                2);
  for (int i = 2; i < argc; ++i) // --help anywhere: the help, whatever else the line holds
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << (*command)->help();
      return 0;
    }
  try {
    app.parse(argc, argv); // the command runs from its callback
    return 0;
  } catch (const CLI::ParseError& e) { // bad usage: exit 1
    return fail("error: " + lao::cli::parseErrorLine(e), 1);
  } catch (const lao::EnvironmentError& e) { // the machine lacks something: exit 2
    return fail(std::string("error: ") + e.what(), 2);
  } catch (const lao::Error& e) { // bad input: exit 1; the library's own report with --verbose only
    if (!e.detail().empty() && std::find(argv, argv + argc, std::string("--verbose")) != argv + argc)
      std::cerr << e.detail() << "\n";
    return fail(std::string("error: ") + e.what(), 1);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), 3);
  }
}
