// Batch jobs over JSON-lines files: the line format, sharding and resume, shared by
// `certigeo batch` and the Python/Ray runner (python -m certigeo.ray_batch), so both write
// the same lines and either can resume the other's output.
//
// Input: one problem object per line (any "kind"); blank lines are skipped.  A problem is
// identified by its 0-based line number in the file ("index"); its optional "id" is copied.
// Output: one JSON object per line, in completion order:
//   {"index": 7, "id": "img_0042", "outcome": "certified", "exit_code": 0,
//    "error": "...", (bad_input only)  "result": {...}, "wall_time_s": 0.12}
// Resume: a result line is finished once it ends with '\n' and parses; a torn last line (a
// process killed mid-write) is cut off, finished indices are skipped on the next run.
#pragma once

#include <cstddef>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "api/solve_problem.h"

namespace certigeo::api {

/// `--shard i/N`: this run solves the lines whose index % count == index.
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
  bool Contains(std::size_t line_index) const { return line_index % count == index; }
};

/// Parses "i/N" (0 <= i < N); false with a message otherwise.
bool ParseShard(const std::string& text, Shard* shard, std::string* why);

/// Solves one input line and returns its result line (without the trailing newline).
/// Malformed JSON or a bad problem gives "outcome": "bad_input" and an "error"; never throws.
nlohmann::json SolveBatchLine(std::size_t index, const std::string& line,
                              const SolveRequest& request);

/// Reads the indices already finished in an existing output file, and cuts a torn last line
/// off the file so that appending continues cleanly.  A missing file is an empty set.
/// Returns false (with a message) if the file exists but cannot be read or repaired, or holds
/// a complete line that is not a result object.  If `exit_codes` is given, it receives the
/// "exit_code" of each finished index (so a resumed run can report on the whole batch).
bool LoadFinished(const std::string& out_path, std::set<std::size_t>* finished, std::string* why,
                  std::map<std::size_t, int>* exit_codes = nullptr);

}  // namespace certigeo::api
