// Copyright 2026 The spherecover Authors.
//
// spherecover: ball covers from the best known covering lattices, for the
// robust MPC of "Bounding the uncertainty in nonlinear robust model
// predictive control using sphere covering". Each subcommand is a thin layer
// over one library entry point; see README.md for the list.
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"

int main(int argc, char** argv) {
  using namespace spherecover;
  CLI::App app{"spherecover: lattice ball covers for robust MPC"};
  // The version and where the data is read from (or why it is not found).
  std::string data;
  try {
    data = DataDirectory();
  } catch (const std::exception& e) {
    data = e.what();
  }
  app.set_version_flag("--version",
                       std::string("spherecover ") + Version() + " (data: " + data + ")");
  app.require_subcommand(1);
  // Help shows every option's default: the value its variable holds when
  // the option is added (subcommands inherit this from the app).
  app.option_defaults()->always_capture_default();
  std::vector<std::pair<CLI::App*, app::Runner>> runners;
  app::RegisterLatticeCommands(app, &runners);
  app::RegisterCoverCommands(app, &runners);
  app::RegisterMpcCommands(app, &runners);
  app::RegisterTableCommands(app, &runners);
  app::RegisterStudyCommands(app, &runners);
  // A required option has no default to show (its variable's initial value
  // is never used).
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* o : sub->get_options()) {
      if (o->get_required()) o->default_str("");
    }
  }
  // CLI11 reports an unknown subcommand only as "a subcommand is required";
  // name the word the user typed instead.
  // An option before any subcommand: CLI11 would only say that a
  // subcommand is required.
  if (argc > 1 && argv[1][0] == '-') {
    const std::string first = argv[1];
    if (first != "-h" && first != "--help" && first != "--version") {
      std::cerr << "spherecover: unknown option '" << first
                << "' (a subcommand must come first; see --help)\n";
      return app::kExitUsage;
    }
  }
  // `spherecover help [subcommand]`, as with git and many other tools.
  if (argc > 1 && std::string(argv[1]) == "help") {
    app.name(argv[0]);  // what parse() would set, for the usage line
    if (argc == 2) {
      std::cout << app.help();
      return app::FlushStandardOutput(0);
    }
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == argv[2]) {
        std::cout << sub->help(argv[0]);
        return app::FlushStandardOutput(0);
      }
    }
  }
  if (argc > 1 && argv[1][0] != '-') {
    const CLI::App* chosen = nullptr;
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == argv[1]) chosen = sub;
      names.push_back(sub->get_name());
    }
    const std::string word =
        argc > 1 && std::string(argv[1]) == "help" && argc > 2 ? argv[2] : argv[1];
    if (chosen == nullptr) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      const std::string near = app::NearestName(word, names);
      std::cerr << "spherecover: unknown subcommand '" << word << "'"
                << (near.empty() ? "" : " (did you mean " + near + "?)") << " (known: " << known
                << ")\n";
      return app::kExitUsage;
    }
    const std::string unknown =
        app::UnknownFlag(*chosen, std::vector<std::string>(argv + 2, argv + argc));
    if (!unknown.empty()) {
      std::cerr << "spherecover: " << unknown << "\n";
      return app::kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "spherecover: " << e.what()
              << (argc == 1 ? " (see spherecover --help or spherecover help)" : "") << "\n";
    return app::kExitUsage;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return app::FlushStandardOutput(run());
  } catch (const InvalidArgumentError& e) {
    std::cerr << "spherecover: " << e.what() << "\n";
    return app::kExitUsage;
  } catch (const DataFileError& e) {
    std::cerr << "spherecover: " << e.what() << "\n";
    return app::kExitData;
  } catch (const std::exception& e) {
    std::cerr << "spherecover: error: " << e.what() << "\n";
    return app::kExitFailure;
  }
  return app::kExitFailure;
}
