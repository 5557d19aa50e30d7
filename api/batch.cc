#include "api/batch.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

namespace certigeo::api {

bool ParseShard(const std::string& text, Shard* shard, std::string* why) {
  const std::size_t slash = text.find('/');
  auto parse = [](const std::string& s, std::size_t* v) {
    if (s.empty() || s.size() > 9) return false;
    std::size_t value = 0;
    for (char c : s) {
      if (c < '0' || c > '9') return false;
      value = value * 10 + static_cast<std::size_t>(c - '0');
    }
    *v = value;
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !parse(text.substr(0, slash), &s.index) ||
      !parse(text.substr(slash + 1), &s.count) || s.count == 0 || s.index >= s.count) {
    *why = "shard must be i/N with 0 <= i < N (e.g. 0/4), got \"";
    *why += text;
    *why += "\"";
    return false;
  }
  *shard = s;
  return true;
}

nlohmann::json SolveBatchLine(std::size_t index, const std::string& line,
                              const SolveRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json out;
  out["index"] = index;
  SolveResponse response;
  nlohmann::json problem = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (problem.is_discarded()) {
    response.error = "malformed JSON";
  } else {
    if (problem.is_object() && problem.contains("id")) out["id"] = problem["id"];
    if (problem.is_object() && problem.contains("kind")) out["kind"] = problem["kind"];
    response = SolveProblem(problem, request);
  }
  out["outcome"] = ToString(response.outcome);
  out["exit_code"] = ExitCode(response.outcome);
  if (!response.error.empty()) out["error"] = response.error;
  out["result"] = response.result.is_null() ? nlohmann::json::object() : response.result;
  out["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

bool LoadFinished(const std::string& out_path, std::set<std::size_t>* finished, std::string* why,
                  std::map<std::size_t, int>* exit_codes) {
  finished->clear();
  if (exit_codes) exit_codes->clear();
  std::error_code ec;
  if (!std::filesystem::exists(out_path, ec)) return true;
  std::string text;
  {
    std::ifstream in(out_path, std::ios::binary);
    if (!in) {
      *why = "cannot read " + out_path;
      return false;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Everything after the last newline is a line whose write was cut short: drop it, it will
  // be solved again.
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) {
    std::filesystem::resize_file(out_path, complete, ec);
    if (ec) {
      *why = "cannot cut the torn last line of " + out_path + ": " + ec.message();
      return false;
    }
  }
  std::size_t pos = 0, line_number = 0;
  while (pos < complete) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("index") ||
        !j["index"].is_number_unsigned()) {
      *why = out_path + ":" + std::to_string(line_number) +
             ": not a batch result line (refusing to append to a file that is not ours)";
      return false;
    }
    const std::size_t index = j["index"].get<std::size_t>();
    finished->insert(index);
    if (exit_codes) (*exit_codes)[index] = j.value("exit_code", 2);
  }
  return true;
}

}  // namespace certigeo::api
