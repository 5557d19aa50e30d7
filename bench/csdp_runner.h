// certigeo::bench — run the external CSDP binary on an SDPA file and parse its result.
//
// The process is timed wall-clock from spawn to exit, as a user running `csdp file.dat-s`
// sees it (process start, file parsing, solve, output).  Its stdout goes to a file that is
// parsed and then ignored; stderr goes to /dev/null.  The child runs in the file's directory so
// a stray param.csdp in the caller's working directory cannot change its settings.
#pragma once

#include <string>

namespace certigeo::bench {

struct CsdpResult {
  bool ran = false;            ///< the process started and exited normally
  int exit_code = -1;          ///< CSDP: 0 success, 1/2 infeasible, 3 partial, 4+ failures
  double wall_s = 0.0;         ///< process wall-clock time
  int iterations = -1;         ///< last "Iter:" number in the log (-1 if none)
  double primal_obj = 0.0;     ///< "Primal objective value:" (CSDP's primal = SDPA's dual <F0,X>)
  double dual_obj = 0.0;       ///< "Dual objective value:"   (CSDP's dual = SDPA's primal c'x)
  bool has_objective = false;
  std::string status;          ///< the "Success: ..." / "Failure: ..." line, or a short note
};

/// Path of the csdp binary: $CERTIGEO_CSDP if set, else /usr/bin/csdp; "" if not executable.
std::string FindCsdp();

/// Runs `csdp sdpa_file` with working directory `work_dir` and parses its log.
CsdpResult RunCsdp(const std::string& csdp, const std::string& sdpa_file,
                   const std::string& work_dir);

/// Parses a CSDP log (exposed for tests).
void ParseCsdpLog(const std::string& log, CsdpResult* result);

}  // namespace certigeo::bench
