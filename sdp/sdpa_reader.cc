// SDPA sparse format (.dat-s) reader.
//
// Layout: optional comment lines ('"' or '*'), then m, nblocks, the block-size line, the m
// objective values (tokens, possibly over several lines), and "matno blkno i j value" lines.
// ',', '(', ')', '{', '}' count as whitespace everywhere.  The header lines may carry a trailing
// annotation such as "= mDIM" (as in SDPA's own examples); anything non-numeric after the
// expected numbers is ignored there.
//
// The input is untrusted: every failure becomes an SdpaError with the file name and 1-based line
// number, sizes are bounded before anything is allocated from them, and memory grows only with
// the data actually read.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <istream>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "sdp/sdpa_io.h"

namespace certigeo::sdp {
namespace {

// Refuse sizes beyond these instead of allocating for them.
constexpr int64_t kMaxVars = 10'000'000;
constexpr int64_t kMaxTotalOrder = 1'000'000;
constexpr int64_t kMaxPsdOrder = 100'000;

bool IsSeparator(char ch) {
  switch (ch) {
    case ' ': case '\t': case '\r': case '\n': case '\v': case '\f':
    case ',': case '(': case ')': case '{': case '}':
      return true;
    default:
      return false;
  }
}

bool IsDigit(char ch) { return ch >= '0' && ch <= '9'; }

// A token that starts like a number; anything else after the header numbers is an annotation.
bool LooksNumeric(std::string_view tok) {
  const char ch = tok.front();
  return IsDigit(ch) || ch == '+' || ch == '-' || ch == '.';
}

// Printable rendering of a token for messages: escapes non-ASCII bytes, caps the length.
std::string Quote(std::string_view tok) {
  constexpr size_t kMaxShown = 40;
  std::string out = "'";
  for (size_t k = 0; k < tok.size() && k < kMaxShown; ++k) {
    const auto byte = static_cast<unsigned char>(tok[k]);
    if (byte >= 0x20 && byte < 0x7f) {
      out += static_cast<char>(byte);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  if (tok.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

bool StartsWithNoCase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t k = 0; k < prefix.size(); ++k) {
    const char ch = s[k] >= 'A' && s[k] <= 'Z' ? static_cast<char>(s[k] - 'A' + 'a') : s[k];
    if (ch != prefix[k]) return false;
  }
  return true;
}

// "nan", "-inf", "Infinity", ... : spelled-out non-finite values.
bool IsNonFiniteWord(std::string_view tok) {
  if (!tok.empty() && (tok.front() == '+' || tok.front() == '-')) tok.remove_prefix(1);
  return StartsWithNoCase(tok, "nan") || StartsWithNoCase(tok, "inf");
}

enum class NumStatus { kOk, kMalformed, kNonFinite, kOutOfRange };

NumStatus ParseInt(std::string_view tok, int64_t* value) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty() || !(IsDigit(tok.front()) || tok.front() == '-')) return NumStatus::kMalformed;
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, *value);
  if (ec == std::errc::result_out_of_range) return NumStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumStatus::kMalformed;
  return NumStatus::kOk;
}

// Decimal exponent of the leading significant digit of a validated number "d.dddE+x"
// (mantissa digits before the exponent marker, `exp10` its value).  Only its sign matters.
int64_t LeadingExponent(std::string_view mantissa, int64_t exp10) {
  const size_t dot = mantissa.find('.');
  const std::string_view int_part = mantissa.substr(0, dot);
  const size_t first = int_part.find_first_not_of('0');
  if (first != std::string_view::npos) {
    return exp10 + static_cast<int64_t>(int_part.size() - first) - 1;
  }
  const std::string_view frac = dot == std::string_view::npos ? "" : mantissa.substr(dot + 1);
  const size_t nz = frac.find_first_not_of('0');
  return exp10 - static_cast<int64_t>(nz == std::string_view::npos ? 0 : nz) - 1;
}

// Fortran-style reals: [+-] digits [. digits] [eEdD [+-] digits], locale independent.
NumStatus ParseReal(std::string_view tok, std::string* scratch, double* value) {
  if (IsNonFiniteWord(tok)) return NumStatus::kNonFinite;
  std::string& s = *scratch;
  s.clear();
  size_t k = 0;
  bool negative = false;
  if (k < tok.size() && (tok[k] == '+' || tok[k] == '-')) negative = tok[k++] == '-';
  if (negative) s += '-';
  const size_t mantissa_begin = k;
  size_t digits = 0;
  auto copy_digits = [&] {
    const size_t begin = k;
    while (k < tok.size() && IsDigit(tok[k])) s += tok[k++];
    return k - begin;
  };
  digits += copy_digits();
  if (k < tok.size() && tok[k] == '.') {
    s += tok[k++];
    digits += copy_digits();
  }
  if (digits == 0) return NumStatus::kMalformed;
  const std::string_view mantissa = tok.substr(mantissa_begin, k - mantissa_begin);
  int64_t exp10 = 0;
  if (k < tok.size() && (tok[k] == 'e' || tok[k] == 'E' || tok[k] == 'd' || tok[k] == 'D')) {
    s += 'e';
    ++k;
    const size_t exp_begin = k;
    if (k < tok.size() && (tok[k] == '+' || tok[k] == '-')) s += tok[k++];
    if (copy_digits() == 0) return NumStatus::kMalformed;
    // Saturate: only the sign of a huge exponent matters below.
    if (ParseInt(tok.substr(exp_begin, k - exp_begin), &exp10) == NumStatus::kOutOfRange) {
      constexpr int64_t kHuge = int64_t{1} << 40;
      exp10 = tok[exp_begin] == '-' ? -kHuge : kHuge;
    }
  }
  if (k != tok.size()) return NumStatus::kMalformed;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow rounds to zero as strtod would.
    if (LeadingExponent(mantissa, exp10) > 0) return NumStatus::kNonFinite;
    *value = negative ? -0.0 : 0.0;
    return NumStatus::kOk;
  }
  if (ec != std::errc() || ptr != s.data() + s.size()) return NumStatus::kMalformed;
  return std::isfinite(*value) ? NumStatus::kOk : NumStatus::kNonFinite;
}

// Reads lines and hands out their tokens one at a time (a single objective line may hold
// millions of values, so tokens are not collected); keeps the 1-based current line number.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}

  // Moves to the next line with at least one token; false at end of input.
  bool NextNonBlank() {
    while (std::getline(in_, text_)) {
      ++line_;
      pos_ = 0;
      SkipSeparators();
      if (pos_ < text_.size()) return true;
    }
    text_.clear();
    pos_ = 0;
    return false;
  }

  // Next token of the current line, or nullopt at its end.
  std::optional<std::string_view> Token() {
    if (pos_ >= text_.size()) return std::nullopt;
    const size_t begin = pos_;
    while (pos_ < text_.size() && !IsSeparator(text_[pos_])) ++pos_;
    const std::string_view tok(text_.data() + begin, pos_ - begin);
    SkipSeparators();
    return tok;
  }

  // Number of tokens left on the current line (consumes them).
  size_t CountRest() {
    size_t n = 0;
    while (Token()) ++n;
    return n;
  }

  bool read_error() const { return in_.bad(); }
  int64_t line() const { return line_; }
  // First non-blank character of the current line (comment detection), or '\0'.
  char first_char() const {
    const size_t k = text_.find_first_not_of(" \t\r\v\f");
    return k == std::string::npos ? '\0' : text_[k];
  }

 private:
  void SkipSeparators() {
    while (pos_ < text_.size() && IsSeparator(text_[pos_])) ++pos_;
  }

  std::istream& in_;
  std::string text_;
  size_t pos_ = 0;
  int64_t line_ = 0;
};

struct RawEntry {
  int matno;
  int block;
  int row;
  int col;
  double value;
};

class Parser {
 public:
  Parser(std::istream& in, const std::string& name, SdpaError* error)
      : lines_(in), name_(name), error_(error) {}

  std::optional<ConicProblem> Run() {
    if (!ReadHeader() || !ReadObjective() || !ReadEntries()) return std::nullopt;
    return Assemble();
  }

 private:
  bool Fail(int64_t line, const std::string& message) {
    if (error_) error_->message = name_ + ": line " + std::to_string(line) + ": " + message;
    return false;
  }

  // Failure at end of input: a read error or the missing item on the line after the last one.
  bool FailEof(const std::string& missing) {
    if (lines_.read_error()) return Fail(lines_.line() + 1, "read error");
    return Fail(lines_.line() + 1, "unexpected end of file: " + missing);
  }

  bool FailNumber(NumStatus status, std::string_view tok, const std::string& what) {
    switch (status) {
      case NumStatus::kNonFinite:
        return Fail(lines_.line(), "non-finite value " + Quote(tok) + " for " + what);
      case NumStatus::kOutOfRange:
        return Fail(lines_.line(), "integer " + Quote(tok) + " out of range for " + what);
      default:
        return Fail(lines_.line(), what + " must be a number, got " + Quote(tok));
    }
  }

  bool FailInt(NumStatus status, std::string_view tok, const std::string& what) {
    if (IsNonFiniteWord(tok)) return FailNumber(NumStatus::kNonFinite, tok, what);
    if (status == NumStatus::kMalformed) {
      return Fail(lines_.line(), what + " must be an integer, got " + Quote(tok));
    }
    return FailNumber(status, tok, what);
  }

  bool IntToken(std::string_view tok, const std::string& what, int64_t* value) {
    const NumStatus status = ParseInt(tok, value);
    return status == NumStatus::kOk || FailInt(status, tok, what);
  }

  bool RealToken(std::string_view tok, const std::string& what, double* value) {
    const NumStatus status = ParseReal(tok, &scratch_, value);
    return status == NumStatus::kOk || FailNumber(status, tok, what);
  }

  // A header line holding one integer and perhaps a non-numeric annotation.
  bool ReadHeaderInt(const std::string& what, bool allow_comments, int64_t* value) {
    while (true) {
      if (!lines_.NextNonBlank()) return FailEof("missing " + what);
      const char ch = lines_.first_char();
      if (!allow_comments || (ch != '"' && ch != '*')) break;
    }
    if (!IntToken(*lines_.Token(), what, value)) return false;
    const auto next = lines_.Token();
    if (next && LooksNumeric(*next)) {
      return Fail(lines_.line(), "unexpected " + Quote(*next) + " after " + what);
    }
    return true;
  }

  bool ReadHeader() {
    int64_t m = 0;
    int64_t nblocks = 0;
    if (!ReadHeaderInt("m (number of constraint matrices)", true, &m)) return false;
    if (m < 0) return Fail(lines_.line(), "m must be >= 0, got " + std::to_string(m));
    if (m > kMaxVars) {
      return Fail(lines_.line(), "m = " + std::to_string(m) + " is too large (limit " +
                                     std::to_string(kMaxVars) + ")");
    }
    if (!ReadHeaderInt("nblocks (number of blocks)", false, &nblocks)) return false;
    if (nblocks <= 0) {
      return Fail(lines_.line(), "nblocks must be >= 1, got " + std::to_string(nblocks));
    }
    if (nblocks > kMaxTotalOrder) {
      return Fail(lines_.line(), "nblocks = " + std::to_string(nblocks) + " is too large (limit " +
                                     std::to_string(kMaxTotalOrder) + ")");
    }
    m_ = static_cast<int>(m);
    return ReadBlockSizes(static_cast<int>(nblocks));
  }

  bool ReadBlockSizes(int nblocks) {
    if (!lines_.NextNonBlank()) return FailEof("missing block sizes");
    int64_t total = 0;
    for (int k = 0; k < nblocks; ++k) {
      const auto tok = lines_.Token();
      if (!tok || !LooksNumeric(*tok)) {
        const std::string stop = tok ? " before " + Quote(*tok) : "";
        return Fail(lines_.line(), "expected " + std::to_string(nblocks) +
                                       " block sizes, found " + std::to_string(k) + stop);
      }
      const auto what = [k] { return "size of block " + std::to_string(k + 1); };
      int64_t size = 0;
      const NumStatus status = ParseInt(*tok, &size);
      if (status != NumStatus::kOk) return FailInt(status, *tok, what());
      if (size == 0) return Fail(lines_.line(), "block size 0 for block " + std::to_string(k + 1));
      if (size > kMaxPsdOrder || size < -kMaxTotalOrder) {
        return Fail(lines_.line(), what() + " = " + std::to_string(size) +
                                       " is too large (limit " + std::to_string(kMaxPsdOrder) +
                                       " for PSD, " + std::to_string(kMaxTotalOrder) +
                                       " for diagonal blocks)");
      }
      const int dim = static_cast<int>(size < 0 ? -size : size);
      total += dim;
      if (total > kMaxTotalOrder) {
        return Fail(lines_.line(), "total matrix order exceeds the limit of " +
                                       std::to_string(kMaxTotalOrder));
      }
      cones_.push_back({size < 0 ? ConeKind::Nonnegative : ConeKind::PSD, dim});
    }
    const auto extra = lines_.Token();
    if (extra && LooksNumeric(*extra)) {
      const size_t found = static_cast<size_t>(nblocks) + 1 + lines_.CountRest();
      return Fail(lines_.line(), "expected " + std::to_string(nblocks) + " block sizes, found " +
                                     std::to_string(found));
    }
    return true;
  }

  bool ReadObjective() {
    // Grown as values arrive: a huge m in a short file costs nothing.
    c_.reserve(static_cast<size_t>(std::min(m_, 4096)));
    bool have_line = false;
    while (static_cast<int>(c_.size()) < m_) {
      const auto tok = have_line ? lines_.Token() : std::nullopt;
      if (!tok) {
        have_line = lines_.NextNonBlank();
        if (!have_line) {
          return FailEof("objective vector c has " + std::to_string(c_.size()) + " of " +
                         std::to_string(m_) + " entries");
        }
        continue;
      }
      double value = 0.0;
      const NumStatus status = ParseReal(*tok, &scratch_, &value);
      if (status != NumStatus::kOk) {
        return FailNumber(status, *tok, "c[" + std::to_string(c_.size() + 1) + "]");
      }
      c_.push_back(value);
    }
    const auto extra = have_line ? lines_.Token() : std::nullopt;
    if (extra && LooksNumeric(*extra)) {
      return Fail(lines_.line(), "objective vector c has more than m = " + std::to_string(m_) +
                                     " entries (extra " + Quote(*extra) + ")");
    }
    return true;
  }

  bool ReadEntries() {
    while (lines_.NextNonBlank()) {
      if (!ReadEntry()) return false;
    }
    if (lines_.read_error()) return FailEof("");
    return true;
  }

  bool ReadEntry() {
    std::string_view toks[5];
    size_t count = 0;
    while (count < 5) {
      const auto tok = lines_.Token();
      if (!tok) break;
      toks[count++] = *tok;
    }
    count += lines_.CountRest();
    if (count != 5) {
      return Fail(lines_.line(), "expected 5 fields 'matno blkno i j value', found " +
                                     std::to_string(count));
    }
    int64_t matno = 0, blkno = 0, i = 0, j = 0;
    double value = 0.0;
    if (!IntToken(toks[0], "matno", &matno) || !IntToken(toks[1], "blkno", &blkno) ||
        !IntToken(toks[2], "row index i", &i) || !IntToken(toks[3], "column index j", &j) ||
        !RealToken(toks[4], "entry value", &value)) {
      return false;
    }
    if (matno < 0 || matno > m_) {
      return Fail(lines_.line(), "matno " + std::to_string(matno) + " out of range [0, " +
                                     std::to_string(m_) + "]");
    }
    if (blkno < 1 || blkno > static_cast<int64_t>(cones_.size())) {
      return Fail(lines_.line(), "blkno " + std::to_string(blkno) + " out of range [1, " +
                                     std::to_string(cones_.size()) + "]");
    }
    const Cone& cone = cones_[static_cast<size_t>(blkno - 1)];
    if (i < 1 || i > cone.dim || j < 1 || j > cone.dim) {
      return Fail(lines_.line(), "entry (" + std::to_string(i) + "," + std::to_string(j) +
                                     ") outside block " + std::to_string(blkno) + " of order " +
                                     std::to_string(cone.dim));
    }
    if (cone.kind == ConeKind::Nonnegative && i != j) {
      return Fail(lines_.line(), "off-diagonal entry (" + std::to_string(i) + "," +
                                     std::to_string(j) + ") in diagonal block " +
                                     std::to_string(blkno));
    }
    entries_.push_back({static_cast<int>(matno), static_cast<int>(blkno - 1),
                        static_cast<int>(i - 1), static_cast<int>(j - 1), value});
    return true;
  }

  // Builds parts directly from entries sorted by (matrix, block): SparseBlockMatrix::Add scans
  // all parts per call, which a hostile file with many blocks would make quadratic.
  std::optional<ConicProblem> Assemble() {
    std::sort(entries_.begin(), entries_.end(), [](const RawEntry& a, const RawEntry& b) {
      return a.matno != b.matno ? a.matno < b.matno : a.block < b.block;
    });
    ConicProblem problem;
    problem.cones = std::move(cones_);
    problem.c = Eigen::Map<const Eigen::VectorXd>(c_.data(), static_cast<Eigen::Index>(m_));
    std::vector<double>().swap(c_);
    problem.A.resize(static_cast<size_t>(m_));
    for (const RawEntry& e : entries_) {
      SparseBlockMatrix& mat = e.matno == 0 ? problem.A0 : problem.A[e.matno - 1];
      if (mat.parts.empty() || mat.parts.back().block != e.block) {
        mat.parts.push_back({e.block, {}});
      }
      mat.parts.back().entries.push_back({e.row, e.col, e.value});
    }
    std::vector<RawEntry>().swap(entries_);  // before Normalize's own copies
    problem.Normalize();
    std::string why;
    if (!problem.Validate(&why)) {
      if (error_) error_->message = name_ + ": invalid problem: " + why;
      return std::nullopt;
    }
    return problem;
  }

  LineReader lines_;
  const std::string& name_;
  SdpaError* error_;
  std::string scratch_;
  int m_ = 0;
  std::vector<Cone> cones_;
  std::vector<double> c_;
  std::vector<RawEntry> entries_;
};

// Turns stream exceptions off while parsing (end of file is not an error here) and restores
// the caller's mask.
class ExceptionMaskGuard {
 public:
  explicit ExceptionMaskGuard(std::istream& in) : in_(in), saved_(in.exceptions()) {
    in_.exceptions(std::ios::goodbit);
  }
  ~ExceptionMaskGuard() {
    try {
      in_.exceptions(saved_);
    } catch (...) {
      // The stream is in a failed state the caller asked to hear about; we already reported.
    }
  }
  ExceptionMaskGuard(const ExceptionMaskGuard&) = delete;
  ExceptionMaskGuard& operator=(const ExceptionMaskGuard&) = delete;

 private:
  std::istream& in_;
  std::ios::iostate saved_;
};

}  // namespace

std::optional<ConicProblem> ReadSdpa(std::istream& in, const std::string& name, SdpaError* error) {
  try {
    ExceptionMaskGuard guard(in);
    return Parser(in, name, error).Run();
  } catch (const std::bad_alloc&) {
    if (error) error->message = name + ": out of memory while reading";
  } catch (const std::exception& e) {
    if (error) error->message = name + ": internal error while reading: " + e.what();
  }
  return std::nullopt;
}

std::optional<ConicProblem> ReadSdpa(const std::string& path, SdpaError* error) {
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const int err = errno;
      if (error) error->message = "cannot open '" + path + "': " + std::strerror(err);
      return std::nullopt;
    }
    return ReadSdpa(in, path, error);
  } catch (const std::exception& e) {
    if (error) error->message = "cannot read '" + path + "': " + e.what();
  }
  return std::nullopt;
}

}  // namespace certigeo::sdp
