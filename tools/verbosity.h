// The CLI's global logging level, set by the root options `-q/--quiet` and `-v/--verbose`
// (repeatable) that every subcommand accepts:
//   Quiet    errors only on stderr (no progress bars, no notes)
//   Normal   progress and short notes on stderr
//   Verbose  also solver iteration logs and per-item lines (-v)
//   Debug    everything (-vv)
// Results always go to stdout (or the files asked for), whatever the level.
#pragma once

namespace certigeo::cli {

enum class Verbosity { Quiet = 0, Normal = 1, Verbose = 2, Debug = 3 };

Verbosity GlobalVerbosity();
void SetGlobalVerbosity(Verbosity level);

inline bool Quiet() { return GlobalVerbosity() == Verbosity::Quiet; }
inline bool Verbose() { return GlobalVerbosity() >= Verbosity::Verbose; }

}  // namespace certigeo::cli
