// SDPA sparse format (.dat-s) writer.
//
// SDPA knows only PSD and diagonal blocks, so each cone maps to written blocks as follows:
//   PSD n          -> one block of size n
//   Nonnegative n  -> one block of size -n
//   Zero n         -> two blocks of size -n holding a and -a (a = 0 <=> a >= 0 and -a >= 0)
//   SecondOrder n  -> one n x n PSD arrow block [x0 x1'; x1 x0 I]
// All maps are linear in the coefficients, so Z = sum_i y_i A_i - A_0 lies in the cone exactly
// when its image does, and the written problem has the same optimal value.
//
// Numbers are written with std::to_chars (shortest form that reads back to the same double,
// independent of the locale), so read(write(p)) reproduces p exactly.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "sdp/sdpa_io.h"

namespace certigeo::sdp {
namespace {

// Accumulates the output and hands it to the stream in large pieces.
class Output {
 public:
  explicit Output(std::ostream& out) : out_(out) {}

  void Int(int64_t value) {
    char buf[24];
    const auto res = std::to_chars(buf, buf + sizeof(buf), value);
    buf_.append(buf, res.ptr);
  }
  void Real(double value) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof(buf), value);
    buf_.append(buf, res.ptr);
  }
  void Text(const char* text) { buf_ += text; }
  void Char(char ch) { buf_ += ch; }

  void EndLine() {
    buf_ += '\n';
    if (buf_.size() >= kChunk) Flush();
  }
  bool Flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    return static_cast<bool>(out_);
  }

 private:
  static constexpr size_t kChunk = 1 << 16;
  std::ostream& out_;
  std::string buf_;
};

// Where each cone of the problem lands among the written blocks.
struct Layout {
  std::vector<int64_t> first_block;  ///< 1-based written block index of each cone
  std::vector<int64_t> sizes;        ///< signed SDPA size of each written block
};

Layout MakeLayout(const std::vector<Cone>& cones) {
  Layout layout;
  for (const Cone& cone : cones) {
    layout.first_block.push_back(static_cast<int64_t>(layout.sizes.size()) + 1);
    switch (cone.kind) {
      case ConeKind::PSD:
      case ConeKind::SecondOrder:
        layout.sizes.push_back(cone.dim);
        break;
      case ConeKind::Nonnegative:
        layout.sizes.push_back(-cone.dim);
        break;
      case ConeKind::Zero:
        layout.sizes.push_back(-cone.dim);
        layout.sizes.push_back(-cone.dim);
        break;
    }
  }
  return layout;
}

class MatrixWriter {
 public:
  MatrixWriter(const std::vector<Cone>& cones, const Layout& layout, Output* out)
      : cones_(cones), layout_(layout), out_(*out) {}

  void Write(const SparseBlockMatrix& mat, int64_t matno) {
    for (const BlockEntries& part : mat.parts) {
      const Cone& cone = cones_[part.block];
      const int64_t blk = layout_.first_block[part.block];
      for (const Entry& e : part.entries) {
        if (e.value != 0.0) WriteEntry(cone, matno, blk, e);
      }
    }
  }

 private:
  void WriteEntry(const Cone& cone, int64_t matno, int64_t blk, const Entry& e) {
    const int64_t i = e.row + 1;
    switch (cone.kind) {
      case ConeKind::PSD:
        Line(matno, blk, std::min(e.row, e.col) + 1, std::max(e.row, e.col) + 1, e.value);
        break;
      case ConeKind::Nonnegative:
        Line(matno, blk, i, i, e.value);
        break;
      case ConeKind::Zero:
        Line(matno, blk, i, i, e.value);
        Line(matno, blk + 1, i, i, -e.value);
        break;
      case ConeKind::SecondOrder:
        // x0 sits on the whole diagonal of the arrow, x_k at (1, k+1).
        if (e.row == 0) {
          for (int64_t k = 1; k <= cone.dim; ++k) Line(matno, blk, k, k, e.value);
        } else {
          Line(matno, blk, 1, i, e.value);
        }
        break;
    }
  }

  void Line(int64_t matno, int64_t blk, int64_t i, int64_t j, double value) {
    out_.Int(matno);
    out_.Char(' ');
    out_.Int(blk);
    out_.Char(' ');
    out_.Int(i);
    out_.Char(' ');
    out_.Int(j);
    out_.Char(' ');
    out_.Real(value);
    out_.EndLine();
  }

  const std::vector<Cone>& cones_;
  const Layout& layout_;
  Output& out_;
};

void WriteHeader(const ConicProblem& problem, const Layout& layout, Output* out) {
  bool converted = false;
  for (const Cone& cone : problem.cones) {
    converted |= cone.kind == ConeKind::Zero || cone.kind == ConeKind::SecondOrder;
  }
  out->Text("\"certigeo SDPA export: ");
  out->Int(problem.num_blocks());
  out->Text(" cones -> ");
  out->Int(static_cast<int64_t>(layout.sizes.size()));
  out->Text(" blocks");
  if (converted) out->Text(" (zero cones as two diagonal blocks, second-order cones as arrows)");
  out->Text("\"");
  out->EndLine();
  out->Int(problem.num_vars());
  out->EndLine();
  out->Int(static_cast<int64_t>(layout.sizes.size()));
  out->EndLine();
  for (size_t k = 0; k < layout.sizes.size(); ++k) {
    if (k > 0) out->Char(' ');
    out->Int(layout.sizes[k]);
  }
  out->EndLine();
  for (Eigen::Index k = 0; k < problem.c.size(); ++k) {
    if (k > 0) out->Char(' ');
    out->Real(problem.c[k]);
  }
  out->EndLine();
}

}  // namespace

bool WriteSdpa(const ConicProblem& problem, std::ostream& out, std::string* why) {
  std::string local;
  if (!why) why = &local;
  try {
    if (!problem.Validate(why)) {
      *why = "cannot write an invalid problem: " + *why;
      return false;
    }
    const Layout layout = MakeLayout(problem.cones);
    Output output(out);
    WriteHeader(problem, layout, &output);
    MatrixWriter writer(problem.cones, layout, &output);
    writer.Write(problem.A0, 0);
    for (int i = 0; i < problem.num_vars(); ++i) writer.Write(problem.A[i], i + 1);
    if (!output.Flush() || !out.flush()) {
      *why = "write error on the output stream";
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    *why = std::string("error while writing: ") + e.what();
  }
  return false;
}

bool WriteSdpa(const ConicProblem& problem, const std::string& path, std::string* why) {
  std::string local;
  if (!why) why = &local;
  try {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int err = errno;
      *why = "cannot open '" + path + "' for writing: " + std::strerror(err);
      return false;
    }
    if (!WriteSdpa(problem, out, why)) {
      *why = path + ": " + *why;
      return false;
    }
    out.close();
    if (!out) {
      *why = "error closing '" + path + "'";
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    *why = "cannot write '" + path + "': " + e.what();
  }
  return false;
}

}  // namespace certigeo::sdp
