// certigeo::sdp — SDPA sparse format (.dat-s) reader and writer.
//
// The file's problem is SDPA's  min c'x s.t. sum_i x_i F_i - F_0 >= 0, which is exactly
// ConicProblem's (P): F_0 -> A0, F_i -> A[i-1], c -> c.  Negative block sizes are diagonal
// (Nonnegative) blocks.  SDPA has no Zero or SecondOrder blocks, so WriteSdpa writes an equivalent
// problem with the same optimal value: a Zero block as two Nonnegative blocks (a >= 0, -a >= 0)
// and a SecondOrder cone (x0, x1) as the PSD arrow matrix [x0 x1'; x1 x0 I].
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "sdp/problem.h"

namespace certigeo::sdp {

/// Parse error with the file name and 1-based line number in the message.
struct SdpaError {
  std::string message;
};

/// Reads an SDPA sparse file.  On failure returns nullopt and fills *error.
std::optional<ConicProblem> ReadSdpa(const std::string& path, SdpaError* error);
/// Same, from a stream; `name` is used in messages.
std::optional<ConicProblem> ReadSdpa(std::istream& in, const std::string& name, SdpaError* error);

/// Writes `problem` in SDPA sparse format with full precision (see above for Zero and
/// SecondOrder cones).  Returns false (and *why) on I/O failure.
bool WriteSdpa(const ConicProblem& problem, std::ostream& out, std::string* why);
bool WriteSdpa(const ConicProblem& problem, const std::string& path, std::string* why);

}  // namespace certigeo::sdp
