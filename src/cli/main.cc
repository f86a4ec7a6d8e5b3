// hotrack — the command-line tool: `hotrack <subcommand> --help` for each.
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "hotrack/version.h"

int main(int argc, char** argv) {
  CLI::App app{"hotrack: real-time tracking of a hand and the object it holds, from RGB-D"};
  app.set_version_flag("--version", hotrack::versionString());
  app.require_subcommand(1);

  std::map<const CLI::App*, hotrack_cli::Command> commands;
  auto add = [&](hotrack_cli::Command command) {
    commands[app.get_subcommands({}).back()] = std::move(command);
  };
  add(hotrack_cli::addInfoCommand(app));
  add(hotrack_cli::addSynthCommand(app));
  add(hotrack_cli::addModelCommand(app));
  add(hotrack_cli::addTrackCommand(app));
  add(hotrack_cli::addEvalCommand(app));
  add(hotrack_cli::addEvalForestCommand(app));
  add(hotrack_cli::addTrainForestCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    auto it = commands.find(sub);
    if (it != commands.end()) return it->second();
  }
  std::cerr << "hotrack: no subcommand given (see --help)\n";
  return 2;
}
