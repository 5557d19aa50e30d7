// certigeo::io — internal text helpers shared by the readers (not part of the public API).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/result.h"

namespace certigeo::io::detail {

/// Strips spaces, tabs, CR and LF from both ends.
std::string_view Trim(std::string_view s);
/// Splits file contents into lines at '\n' (a final '\n' does not start an extra line).
std::vector<std::string_view> SplitLines(std::string_view text);
/// Splits at runs of blanks (space, tab, CR).
std::vector<std::string_view> SplitBlanks(std::string_view s);

/// Whole-token parses (no trailing characters).  ParseDouble accepts nan/inf; callers check.
std::optional<double> ParseDouble(std::string_view s);
std::optional<std::int64_t> ParseInt64(std::string_view s);
std::optional<std::uint64_t> ParseUint64(std::string_view s);
std::optional<std::uint32_t> ParseUint32(std::string_view s);
/// Parses a finite double into *out; otherwise explains in *why, naming `field`.
bool ParseFinite(std::string_view tok, double* out, std::string* why, std::string_view field);

/// Reads a whole file.  Returns nullopt (and fills *why) on failure.
std::optional<std::string> ReadFile(const std::string& path, std::string* why);

/// Shortest decimal form that reads back to the same double.
std::string FormatDouble(double v);

/// "path:line: " prefix for messages.
std::string Where(const std::string& path, std::size_t line);
/// The error "path:line: what".
Status LineError(const std::string& path, std::size_t line, const std::string& what);

}  // namespace certigeo::io::detail
