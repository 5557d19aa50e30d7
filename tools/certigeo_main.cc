// certigeo — certified global optimization for robust geometric vision.
#include <algorithm>
#include <iostream>

#include "tools/commands.h"
#include "tools/verbosity.h"

int main(int argc, char** argv) {
  CLI::App app{"certigeo: robust geometric vision solved to a certified global optimum"};
  app.require_subcommand(1);
  app.fallthrough();  // the global options below may also follow the subcommand
  app.footer(
      "Exit codes: 0 certified answer, 1 solved but not certified, 2 bad input or usage\n"
      "(compare: 3 when a peer beats a certified result).  Docs: docs/*.md.");
  int verbose_count = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose_count,
               "more log output on stderr (-v solver logs, -vv everything)");
  app.add_flag("-q,--quiet", quiet, "errors only on stderr (no progress)");
  int exit_code = certigeo::cli::kExitCertified;
  for (const auto& [name, registration] : certigeo::cli::TopCommands()) {
    registration(&app, &exit_code);
  }
  // The level must be known before a subcommand's callback runs.
  app.parse_complete_callback([&] {
    using certigeo::cli::Verbosity;
    certigeo::cli::SetGlobalVerbosity(
        quiet ? Verbosity::Quiet
              : static_cast<Verbosity>(std::min(3, 1 + verbose_count)));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : certigeo::cli::kExitBadInput;
  }
  return exit_code;
}
