// certigeo — certified global optimization for robust geometric vision.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "sdp/blas.h"
#include "tools/commands.h"
#include "tools/verbosity.h"

namespace {

// OpenBLAS chooses its kernels when it loads and reads OPENBLAS_CORETYPE only then: when it
// fell back to its generic kernels on a CPU it does not know (sdp/blas.h), run this program
// again, once, with the better core named.  CERTIGEO_BLAS_REEXEC=0 turns this off.  The
// environment is inherited, so peers started from here (csdp in `bench`) get the same kernels.
void ReexecWithBetterBlasKernels(char** argv) {
  const char* opt = std::getenv("CERTIGEO_BLAS_REEXEC");
  if (opt && std::string(opt) == "0") return;
  const std::string core = certigeo::sdp::SuggestedOpenBlasCore();
  if (core.empty()) return;  // also empty once OPENBLAS_CORETYPE is set: no second exec
  if (setenv("OPENBLAS_CORETYPE", core.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("OPENBLAS_CORETYPE");  // exec failed: carry on with the kernels loaded
}

// glibc hands the top of the heap back to the system once more than M_TRIM_THRESHOLD is free
// there (128 KiB, raised only as large blocks come and go) and serves large requests by fresh
// mappings.  This program solves thousands of SDPs in a row (a branch and bound, `bench`), each
// one-shot solve allocating and freeing its workspace: with the defaults, whether those pages
// were faulted in anew on every solve depended on where older allocations happened to sit (in
// `bench sdp`, rand22d took 152 minor faults and 3.0 ms per solve, against none and 2.55 ms in
// a stand-alone loop).  Keep up to 64 MiB free and serve requests below 32 MiB from the heap.
void KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  ReexecWithBetterBlasKernels(argv);
  KeepFreedMemoryForReuse();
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
