// certigeo — certified global optimization for robust geometric vision.
#include <iostream>

#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"certigeo: robust geometric vision solved to a certified global optimum"};
  app.require_subcommand(1);
  int exit_code = certigeo::cli::kExitCertified;
  for (const auto& [name, registration] : certigeo::cli::TopCommands()) {
    registration(&app, &exit_code);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : certigeo::cli::kExitBadInput;
  }
  return exit_code;
}
