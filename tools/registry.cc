#include "tools/registry.h"

namespace certigeo::cli {

namespace {
// Function-local statics: registrations run during static initialization of other files, in
// an unspecified order, so the tables must be built on first use.
std::map<std::string, SolveKindHandler>& MutableSolveKinds() {
  static std::map<std::string, SolveKindHandler> table;
  return table;
}
std::map<std::string, CommandRegistration>& MutableTopCommands() {
  static std::map<std::string, CommandRegistration> table;
  return table;
}
std::map<std::string, CommandRegistration>& MutableBenchCommands() {
  static std::map<std::string, CommandRegistration> table;
  return table;
}
}  // namespace

bool RegisterSolveKind(const std::string& kind, SolveKindHandler handler) {
  return MutableSolveKinds().emplace(kind, handler).second;
}
bool RegisterTopCommand(const std::string& name, CommandRegistration registration) {
  return MutableTopCommands().emplace(name, registration).second;
}
bool RegisterBenchCommand(const std::string& name, CommandRegistration registration) {
  return MutableBenchCommands().emplace(name, registration).second;
}

const std::map<std::string, SolveKindHandler>& SolveKinds() { return MutableSolveKinds(); }
const std::map<std::string, CommandRegistration>& TopCommands() { return MutableTopCommands(); }
const std::map<std::string, CommandRegistration>& BenchCommands() { return MutableBenchCommands(); }

}  // namespace certigeo::cli

#include "tools/verbosity.h"

namespace certigeo::cli {

namespace {
Verbosity g_verbosity = Verbosity::Normal;
}  // namespace

Verbosity GlobalVerbosity() { return g_verbosity; }
void SetGlobalVerbosity(Verbosity level) { g_verbosity = level; }

}  // namespace certigeo::cli
