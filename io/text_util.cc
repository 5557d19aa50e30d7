#include "io/text_util.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

namespace certigeo::io::detail {

std::string_view Trim(std::string_view s) {
  constexpr std::string_view kBlank = " \t\r\n";
  const auto b = s.find_first_not_of(kBlank);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(kBlank);
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> SplitBlanks(std::string_view s) {
  constexpr std::string_view kBlank = " \t\r\n";
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    i = s.find_first_not_of(kBlank, i);
    if (i == std::string_view::npos) break;
    std::size_t j = s.find_first_of(kBlank, i);
    if (j == std::string_view::npos) j = s.size();
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

namespace {
template <class T>
std::optional<T> ParseWhole(std::string_view s) {
  if (s.empty()) return std::nullopt;
  if (s.front() == '+') {  // from_chars rejects a leading '+'
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return std::nullopt;
  }
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}
}  // namespace

std::optional<double> ParseDouble(std::string_view s) { return ParseWhole<double>(s); }
std::optional<std::int64_t> ParseInt64(std::string_view s) { return ParseWhole<std::int64_t>(s); }
std::optional<std::uint64_t> ParseUint64(std::string_view s) { return ParseWhole<std::uint64_t>(s); }
std::optional<std::uint32_t> ParseUint32(std::string_view s) { return ParseWhole<std::uint32_t>(s); }

std::optional<std::string> ReadFile(const std::string& path, std::string* why) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::ostringstream os;
    os << path << ": " << (std::filesystem::exists(path, ec) ? "not a regular file" : "file not found");
    *why = os.str();
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::ostringstream os;
    os << path << ": cannot open file (" << std::strerror(errno) << ")";
    *why = os.str();
    return std::nullopt;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) {
    std::ostringstream os;
    os << path << ": read error";
    *why = os.str();
    return std::nullopt;
  }
  return buf.str();
}

std::string FormatDouble(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return "nan";
  return std::string(buf, ptr);
}

std::string Where(const std::string& path, std::size_t line) {
  std::ostringstream os;
  os << path << ":" << line << ": ";
  return os.str();
}

Status LineError(const std::string& path, std::size_t line, const std::string& what) {
  std::string msg = Where(path, line);
  msg += what;
  return Status::Error(std::move(msg));
}

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = text.find('\n', i);
    if (j == std::string_view::npos) j = text.size();
    lines.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  return lines;
}
bool ParseFinite(std::string_view tok, double* out, std::string* why, std::string_view field) {
  const auto v = ParseDouble(tok);
  std::ostringstream os;
  if (!v) {
    os << field << ": '" << tok << "' is not a number";
    *why = os.str();
    return false;
  }
  if (!std::isfinite(*v)) {
    os << field << ": '" << tok << "' is not finite (NaN/inf)";
    *why = os.str();
    return false;
  }
  *out = *v;
  return true;
}

}  // namespace certigeo::io::detail
