// popup90 command line: every command group registers its subcommands (commands.hpp); main parses
// the arguments, runs the command they chose and turns errors into messages and exit codes.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "popup90/base/cleanup.hpp"
#include "popup90/base/error.hpp"

using namespace popup90;

int main(int argc, char** argv) {
  install_interrupt_cleanup();
  CLI::App app{"popup90: turns a pop-up design into a fabricatable 90-degree pop-up (parametric OpenSCAD + STL)"};
  app.set_version_flag("--version", std::string("popup90 ") + POPUP90_VERSION);
  app.require_subcommand(1);
  cli::Command chosen;
  cli::add_design_commands(app, chosen);
  cli::add_edit_commands(app, chosen);
  cli::add_watch_command(app, chosen);
  cli::add_tune_commands(app, chosen);
  cli::add_auto_command(app, chosen);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : cli::kBadInput;
  }
  try {
    return chosen ? chosen() : 0;
  } catch (const Error& e) {
    cli::print_error(e.what());
  } catch (const std::exception& e) {
    cli::print_error(std::string("internal error: ") + e.what());
  }
  return cli::kBadInput;
}
