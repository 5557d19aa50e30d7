// Tests for the SDPA sparse format reader and writer (sdp/sdpa_io.h).
#include "sdp/sdpa_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

namespace certigeo::sdp {
namespace {

namespace fs = std::filesystem;

constexpr const char* kName = "mem.dat-s";

fs::path SdplibDir() { return fs::path(CERTIGEO_SHARED_DATA_DIR) / "sdplib"; }

std::optional<ConicProblem> ReadText(const std::string& text, SdpaError* error) {
  std::istringstream in(text);
  return ReadSdpa(in, kName, error);
}

std::string WriteText(const ConicProblem& problem) {
  std::ostringstream out;
  std::string why;
  EXPECT_TRUE(WriteSdpa(problem, out, &why)) << why;
  return out.str();
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Reading `text` must fail; the message names the stream, the line and `detail`.
void ExpectReadError(const std::string& text, int line, const std::string& detail) {
  SdpaError error;
  const auto problem = ReadText(text, &error);
  EXPECT_FALSE(problem.has_value()) << "input accepted:\n" << text;
  const std::string where = std::string(kName) + ": line " + std::to_string(line) + ":";
  EXPECT_TRUE(Contains(error.message, where)) << "want '" << where << "' in: " << error.message;
  EXPECT_TRUE(Contains(error.message, detail)) << "want '" << detail << "' in: " << error.message;
}

// A valid header (m = 2; a 2x2 PSD block and a diagonal block of size 2) whose entries start
// on line 5.
std::string WithEntries(const std::string& entries) { return "2\n2\n2 -2\n1 1\n" + entries; }

::testing::AssertionResult SameMatrix(const SparseBlockMatrix& a, const SparseBlockMatrix& b) {
  if (a.parts.size() != b.parts.size()) {
    return ::testing::AssertionFailure()
           << a.parts.size() << " vs " << b.parts.size() << " nonzero blocks";
  }
  for (size_t p = 0; p < a.parts.size(); ++p) {
    const auto& pa = a.parts[p];
    const auto& pb = b.parts[p];
    if (pa.block != pb.block || pa.entries.size() != pb.entries.size()) {
      return ::testing::AssertionFailure() << "part " << p << ": block " << pa.block << " ("
                                           << pa.entries.size() << " entries) vs " << pb.block
                                           << " (" << pb.entries.size() << ")";
    }
    for (size_t k = 0; k < pa.entries.size(); ++k) {
      const Entry& ea = pa.entries[k];
      const Entry& eb = pb.entries[k];
      if (ea.row != eb.row || ea.col != eb.col || ea.value != eb.value) {
        return ::testing::AssertionFailure()
               << "block " << pa.block << " entry " << k << ": (" << ea.row << "," << ea.col
               << ")=" << ea.value << " vs (" << eb.row << "," << eb.col << ")=" << eb.value;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SameProblem(const ConicProblem& a, const ConicProblem& b) {
  if (a.cones.size() != b.cones.size()) {
    return ::testing::AssertionFailure() << a.cones.size() << " vs " << b.cones.size() << " cones";
  }
  for (size_t k = 0; k < a.cones.size(); ++k) {
    if (a.cones[k].kind != b.cones[k].kind || a.cones[k].dim != b.cones[k].dim) {
      return ::testing::AssertionFailure() << "cone " << k << " differs";
    }
  }
  if (a.c.size() != b.c.size()) return ::testing::AssertionFailure() << "c sizes differ";
  for (Eigen::Index k = 0; k < a.c.size(); ++k) {
    if (a.c[k] != b.c[k]) {
      return ::testing::AssertionFailure() << "c[" << k << "]: " << a.c[k] << " vs " << b.c[k];
    }
  }
  if (auto r = SameMatrix(a.A0, b.A0); !r) return r << " (in A0)";
  if (a.A.size() != b.A.size()) return ::testing::AssertionFailure() << "m differs";
  for (size_t i = 0; i < a.A.size(); ++i) {
    if (auto r = SameMatrix(a.A[i], b.A[i]); !r) return r << " (in A" << i + 1 << ")";
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------------
// SDPLIB: real files checked against an independent table.

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  return fields;
}

struct CsvRow {
  std::string m;
  std::string blocks;
  std::string n_total;
  std::string in_dir;
};

std::map<std::string, CsvRow> ReadOptimalValuesCsv(const fs::path& path) {
  std::ifstream in(path);
  std::map<std::string, CsvRow> rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = SplitCsvLine(line);
  auto column = [&](const std::string& name) {
    for (size_t k = 0; k < header.size(); ++k) {
      if (header[k] == name) return k;
    }
    throw std::runtime_error("column " + name + " missing in " + path.string());
  };
  const size_t problem_col = column("problem"), m_col = column("m"),
               blocks_col = column("blocks"), n_col = column("n_total"),
               dir_col = column("file_in_this_dir");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != header.size()) throw std::runtime_error("bad CSV row: " + line);
    rows[f[problem_col]] = {f[m_col], f[blocks_col], f[n_col], f[dir_col]};
  }
  return rows;
}

TEST(SdpaSdplib, HeadersMatchOptimalValuesCsv) {
  const fs::path dir = SdplibDir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "SDPLIB data not found at " << dir;
  const auto rows = ReadOptimalValuesCsv(dir / "optimal_values.csv");
  ASSERT_FALSE(rows.empty()) << "cannot read " << dir / "optimal_values.csv";

  int files = 0;
  for (const auto& item : fs::directory_iterator(dir)) {
    const fs::path path = item.path();
    if (path.extension() != ".dat-s") continue;
    if (fs::file_size(path) > (2u << 20)) continue;  // the brief's size limit; none is larger
    SCOPED_TRACE(path.string());
    ++files;
    const auto row = rows.find(path.stem().string());
    ASSERT_NE(row, rows.end()) << "no CSV row for " << path.stem();
    EXPECT_EQ(row->second.in_dir, "yes");

    SdpaError error;
    const auto problem = ReadSdpa(path.string(), &error);
    ASSERT_TRUE(problem.has_value()) << error.message;
    EXPECT_EQ(std::to_string(problem->num_vars()), row->second.m);
    EXPECT_EQ(problem->c.size(), problem->num_vars());

    std::istringstream sizes(row->second.blocks);
    std::vector<int> expected;
    for (int size; sizes >> size;) expected.push_back(size);
    ASSERT_EQ(problem->num_blocks(), static_cast<int>(expected.size()));
    int total = 0;
    for (size_t k = 0; k < expected.size(); ++k) {
      const Cone& cone = problem->cones[k];
      EXPECT_EQ(cone.kind, expected[k] < 0 ? ConeKind::Nonnegative : ConeKind::PSD) << k;
      EXPECT_EQ(cone.dim, std::abs(expected[k])) << k;
      total += cone.dim;
    }
    EXPECT_EQ(std::to_string(total), row->second.n_total);
    int entries = problem->A0.NumEntries();
    for (const auto& a : problem->A) entries += a.NumEntries();
    EXPECT_GT(entries, 0);
  }
  int listed = 0;
  for (const auto& [name, row] : rows) listed += row.in_dir == "yes" ? 1 : 0;
  EXPECT_EQ(files, listed) << "every file marked present in the CSV is parsed";
  EXPECT_GE(files, 60);
}

TEST(SdpaSdplib, RoundTripIsExact) {
  const fs::path dir = SdplibDir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "SDPLIB data not found at " << dir;
  // Plain, braced/comma (gpp, mcp), commented (qap), many-block (truss) and LP-block (arch) files.
  for (const char* stem : {"truss1", "truss4", "control1", "hinf1", "gpp100", "mcp100", "qap5",
                           "arch0", "theta1", "infp1"}) {
    SCOPED_TRACE(stem);
    SdpaError error;
    const auto first = ReadSdpa((dir / (std::string(stem) + ".dat-s")).string(), &error);
    ASSERT_TRUE(first.has_value()) << error.message;
    const std::string text = WriteText(*first);
    const auto second = ReadText(text, &error);
    ASSERT_TRUE(second.has_value()) << error.message;
    EXPECT_TRUE(SameProblem(*first, *second));
    EXPECT_EQ(WriteText(*second), text) << "writing is deterministic";
  }
}

TEST(SdpaSdplib, Truss1ContentsSpotCheck) {
  const fs::path dir = SdplibDir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "SDPLIB data not found at " << dir;
  SdpaError error;
  const auto p = ReadSdpa((dir / "truss1.dat-s").string(), &error);
  ASSERT_TRUE(p.has_value()) << error.message;
  // Header "6 / 7 / 2 2 2 2 2 2 1 / -1.0 -0.0 -2.0 -0.0 -0.0 -0.0", first entry "0 7 1 1 -1.0".
  EXPECT_EQ(p->c[0], -1.0);
  EXPECT_EQ(p->c[2], -2.0);
  ASSERT_EQ(p->A0.parts.size(), 1u);
  EXPECT_EQ(p->A0.parts[0].block, 6);
  ASSERT_EQ(p->A0.parts[0].entries.size(), 1u);
  EXPECT_EQ(p->A0.parts[0].entries[0].value, -1.0);
  // "2 2 1 2 -1.000000999999999918": A[1], block index 1, (0,1).
  bool found = false;
  for (const auto& part : p->A[1].parts) {
    for (const auto& e : part.entries) {
      if (part.block == 1 && e.row == 0 && e.col == 1) {
        found = true;
        EXPECT_EQ(e.value, -1.000000999999999918);
      }
    }
  }
  EXPECT_TRUE(found);
}

// ---------------------------------------------------------------------------------------------
// Hand-made files.

TEST(SdpaReader, ParsesHandMadeFile) {
  const std::string text =
      "\"a comment line\"\n"
      "* another comment\n"
      "   2  = mDIM\n"
      "2 = nBLOCK\n"
      "{3, -2} = bLOCKsTRUCT\n"
      "(1.5,\n"
      "  -2.0D+00)\n"
      "0 1 1 1 1.0\n"
      "0 1 2 1 0.5\n"          // lower triangle
      "0 2 2 2 3.0E-1\n"       // diagonal block
      "1 1 1 3 2.5d-1\n"
      "1 1 3 3 -1\n"
      "1 1 3 3 -1\n"           // duplicate: summed
      "\n"
      "2 2 1 1 +4e0\n"
      "2 1 3 2 1e-3\n"         // lower triangle
      "2 1 1 1 0.0\n";         // explicit zero: dropped
  SdpaError error;
  const auto p = ReadText(text, &error);
  ASSERT_TRUE(p.has_value()) << error.message;

  ConicProblem want;
  want.cones = {{ConeKind::PSD, 3}, {ConeKind::Nonnegative, 2}};
  want.c = Eigen::Vector2d(1.5, -2.0);
  want.A0.parts = {{0, {{0, 0, 1.0}, {0, 1, 0.5}}}, {1, {{1, 1, 0.3}}}};
  want.A.resize(2);
  want.A[0].parts = {{0, {{0, 2, 0.25}, {2, 2, -2.0}}}};
  want.A[1].parts = {{0, {{1, 2, 1e-3}}}, {1, {{0, 0, 4.0}}}};
  EXPECT_TRUE(SameProblem(*p, want));
}

TEST(SdpaReader, AcceptsCrlfTabsAndSplitObjective) {
  const std::string text =
      "1\r\n1\r\n-3\r\n\r\n  7.25\r\n0\t1\t2\t2\t1.0\r\n1 1 3 3 -5e-1\r\n";
  SdpaError error;
  const auto p = ReadText(text, &error);
  ASSERT_TRUE(p.has_value()) << error.message;
  ASSERT_EQ(p->num_blocks(), 1);
  EXPECT_EQ(p->cones[0].kind, ConeKind::Nonnegative);
  EXPECT_EQ(p->cones[0].dim, 3);
  EXPECT_EQ(p->c[0], 7.25);
  ConicProblem want;
  want.cones = p->cones;
  want.c = Eigen::VectorXd::Constant(1, 7.25);
  want.A0.parts = {{0, {{1, 1, 1.0}}}};
  want.A = {SparseBlockMatrix{{{0, {{2, 2, -0.5}}}}}};
  EXPECT_TRUE(SameProblem(*p, want));
}

TEST(SdpaReader, AcceptsZeroConstraintsAndNoEntries) {
  SdpaError error;
  const auto p = ReadText("0\n1\n2\n", &error);
  ASSERT_TRUE(p.has_value()) << error.message;
  EXPECT_EQ(p->num_vars(), 0);
  EXPECT_EQ(p->A0.NumEntries(), 0);
}

TEST(SdpaReader, NumberForms) {
  // Underflow rounds to zero (and is then dropped); subnormals and extremes are kept exactly.
  const auto p = ReadText(WithEntries("0 1 1 1 5e-324\n0 1 1 2 1.7976931348623157e308\n"
                                      "0 1 2 2 1e-400\n1 2 1 1 .5\n1 2 2 2 -7.\n"
                                      "2 1 1 1 0000.25D0\n2 1 2 2 1e-0400\n"),
                          nullptr);
  ASSERT_TRUE(p.has_value());
  ConicProblem want;
  want.cones = {{ConeKind::PSD, 2}, {ConeKind::Nonnegative, 2}};
  want.c = Eigen::Vector2d(1.0, 1.0);
  want.A0.parts = {{0, {{0, 0, 5e-324}, {0, 1, std::numeric_limits<double>::max()}}}};
  want.A.resize(2);
  want.A[0].parts = {{1, {{0, 0, 0.5}, {1, 1, -7.0}}}};
  want.A[1].parts = {{0, {{0, 0, 0.25}}}};
  EXPECT_TRUE(SameProblem(*p, want));
}

TEST(SdpaReader, ExceptionsEnabledStreamIsFine) {
  std::istringstream in(WithEntries("1 1 1 1 2\n"));
  in.exceptions(std::ios::failbit | std::ios::badbit);
  SdpaError error;
  const auto p = ReadSdpa(in, kName, &error);
  EXPECT_TRUE(p.has_value()) << error.message;
  EXPECT_EQ(in.exceptions(), std::ios::failbit | std::ios::badbit);
}

// ---------------------------------------------------------------------------------------------
// Round trips of hand-built problems.

ConicProblem HandProblem() {
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 3}, {ConeKind::Nonnegative, 4}, {ConeKind::PSD, 1}};
  p.c = Eigen::Vector3d(0.1, -1.0 / 3.0, 6.02214076e23);
  p.A0.Add(0, 2, 0, 1.0 / 7.0);  // lower triangle
  p.A0.Add(1, 3, 3, -2.5e300);
  p.A.resize(3);
  p.A[0].Add(0, 0, 0, 5e-324);
  p.A[0].Add(2, 0, 0, std::nextafter(1.0, 2.0));
  p.A[1].Add(0, 1, 2, 3.141592653589793);
  p.A[1].Add(0, 1, 2, 1e-17);    // duplicate: summed on Normalize
  p.A[2].Add(1, 0, 0, -1.0);
  p.A[2].Add(0, 2, 2, 12345.678);
  p.Normalize();
  return p;
}

// AddInOrder looks only at the last part: in block order it builds the parts Add() builds, and
// out of order it splits a block into parts that Normalize() merges to Add()'s matrix.
TEST(SparseBlockMatrix, AddInOrderGivesTheMatrixOfAdd) {
  SparseBlockMatrix a, b;
  for (int blk = 0; blk < 4; ++blk) {
    for (int k = 0; k < 3; ++k) {
      a.Add(blk, k, 2, 0.5 * blk + k);
      b.AddInOrder(blk, k, 2, 0.5 * blk + k);
    }
  }
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (size_t k = 0; k < a.parts.size(); ++k) {
    EXPECT_EQ(a.parts[k].block, b.parts[k].block);
    ASSERT_EQ(a.parts[k].entries.size(), b.parts[k].entries.size());
  }
  // Out of order: block 1 again after block 3.
  a.Add(1, 0, 0, 7.0);
  b.AddInOrder(1, 0, 0, 7.0);
  a.Add(1, 0, 2, 1.0);
  b.AddInOrder(1, 0, 2, 1.0);
  EXPECT_EQ(a.parts.size(), 4u);
  EXPECT_EQ(b.parts.size(), 5u);
  a.Normalize();
  b.Normalize();
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (size_t k = 0; k < a.parts.size(); ++k) {
    EXPECT_EQ(a.parts[k].block, b.parts[k].block);
    ASSERT_EQ(a.parts[k].entries.size(), b.parts[k].entries.size());
    for (size_t t = 0; t < a.parts[k].entries.size(); ++t) {
      EXPECT_EQ(a.parts[k].entries[t].row, b.parts[k].entries[t].row);
      EXPECT_EQ(a.parts[k].entries[t].col, b.parts[k].entries[t].col);
      EXPECT_EQ(a.parts[k].entries[t].value, b.parts[k].entries[t].value);
    }
  }
}

TEST(SdpaRoundTrip, HandMadeProblemIsExact) {
  const ConicProblem p = HandProblem();
  const std::string text = WriteText(p);
  SdpaError error;
  const auto back = ReadText(text, &error);
  ASSERT_TRUE(back.has_value()) << error.message << "\n" << text;
  EXPECT_TRUE(SameProblem(p, *back)) << text;
  EXPECT_EQ(text.front(), '"') << "header comment line";
  EXPECT_TRUE(Contains(text, "\n3\n3\n3 -4 1\n")) << text;
}

TEST(SdpaRoundTrip, ThroughFiles) {
  const ConicProblem p = HandProblem();
  const std::string path = ::testing::TempDir() + "/sdpa_io_test_roundtrip.dat-s";
  std::string why;
  ASSERT_TRUE(WriteSdpa(p, path, &why)) << why;
  SdpaError error;
  const auto back = ReadSdpa(path, &error);
  ASSERT_TRUE(back.has_value()) << error.message;
  EXPECT_TRUE(SameProblem(p, *back));
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------------------------
// Writer conversions.

TEST(SdpaWriter, ConvertsZeroAndSecondOrderCones) {
  ConicProblem p;
  p.cones = {{ConeKind::Zero, 2}, {ConeKind::SecondOrder, 3}, {ConeKind::PSD, 2},
             {ConeKind::Nonnegative, 1}};
  p.c = Eigen::Vector2d(1.0, -2.0);
  p.A0.Add(0, 0, 0, 1.0);
  p.A0.Add(1, 0, 0, 2.0);   // x0 coefficient
  p.A0.Add(1, 2, 2, 3.0);   // x2 coefficient
  p.A.resize(2);
  p.A[0].Add(0, 1, 1, 4.0);
  p.A[0].Add(2, 1, 0, 5.0);  // lower triangle: written as (1,2)
  p.A[1].Add(1, 1, 1, -1.0);
  p.A[1].Add(3, 0, 0, 7.0);
  p.Normalize();

  const std::string text = WriteText(p);
  EXPECT_TRUE(Contains(text, "\n2\n5\n-2 -2 3 2 -1\n1 -2\n")) << text;
  EXPECT_TRUE(Contains(text, "\n1 4 1 2 5\n")) << text;
  SdpaError error;
  const auto w = ReadText(text, &error);
  ASSERT_TRUE(w.has_value()) << error.message;

  ConicProblem want;
  want.cones = {{ConeKind::Nonnegative, 2}, {ConeKind::Nonnegative, 2}, {ConeKind::PSD, 3},
                {ConeKind::PSD, 2}, {ConeKind::Nonnegative, 1}};
  want.c = p.c;
  want.A0.parts = {{0, {{0, 0, 1.0}}},
                   {1, {{0, 0, -1.0}}},
                   {2, {{0, 0, 2.0}, {0, 2, 3.0}, {1, 1, 2.0}, {2, 2, 2.0}}}};
  want.A.resize(2);
  want.A[0].parts = {{0, {{1, 1, 4.0}}}, {1, {{1, 1, -4.0}}}, {3, {{0, 1, 5.0}}}};
  want.A[1].parts = {{2, {{0, 1, -1.0}}}, {4, {{0, 0, 7.0}}}};
  EXPECT_TRUE(SameProblem(*w, want));

  // The arrow of z is PSD exactly when z is in the second-order cone: its smallest eigenvalue is
  // z0 - |z_bar|.  Check on Z = sum_i y_i A_i - A_0 for a few y.
  for (const Eigen::Vector2d& y : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 4.0),
                                  Eigen::Vector2d(-3.0, 0.5)}) {
    BlockMatrix z = BlockMatrix::Zeros(p.cones);
    BlockMatrix zw = BlockMatrix::Zeros(w->cones);
    AddTo(p.cones, p.A0, -1.0, &z);
    AddTo(w->cones, w->A0, -1.0, &zw);
    for (int i = 0; i < 2; ++i) {
      AddTo(p.cones, p.A[i], y[i], &z);
      AddTo(w->cones, w->A[i], y[i], &zw);
    }
    const Eigen::VectorXd soc = z.blocks[1].col(0);
    const double want_min = soc[0] - soc.tail(2).norm();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(zw.blocks[2]);
    EXPECT_NEAR(eig.eigenvalues()[0], want_min, 1e-12);
    // Zero cone: the two diagonal blocks are a and -a.
    EXPECT_TRUE(zw.blocks[0] == z.blocks[0]);
    EXPECT_TRUE(zw.blocks[1] == -z.blocks[0]);
    EXPECT_TRUE(zw.blocks[3] == z.blocks[2]);
  }
}

TEST(SdpaWriter, SecondOrderConeOfDimensionOne) {
  ConicProblem p;
  p.cones = {{ConeKind::SecondOrder, 1}};
  p.c = Eigen::VectorXd::Constant(1, 1.0);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 2.0);
  const std::string text = WriteText(p);
  EXPECT_TRUE(Contains(text, "\n1\n1\n1\n1\n1 1 1 1 2\n")) << text;
}

TEST(SdpaWriter, RejectsInvalidProblem) {
  ConicProblem p;
  p.cones = {{ConeKind::Nonnegative, 2}};
  p.c = Eigen::VectorXd::Zero(1);
  p.A.resize(1);
  p.A[0].Add(0, 0, 1, 1.0);  // off-diagonal in a vector cone
  std::ostringstream out;
  std::string why;
  EXPECT_FALSE(WriteSdpa(p, out, &why));
  EXPECT_TRUE(Contains(why, "invalid problem")) << why;
  EXPECT_TRUE(out.str().empty());
}

TEST(SdpaWriter, ReportsIoFailure) {
  std::string why;
  EXPECT_FALSE(WriteSdpa(HandProblem(), "/nonexistent-dir/x/out.dat-s", &why));
  EXPECT_TRUE(Contains(why, "cannot open '/nonexistent-dir/x/out.dat-s'")) << why;

  std::ostringstream bad;
  bad.setstate(std::ios::badbit);
  EXPECT_FALSE(WriteSdpa(HandProblem(), bad, &why));
  EXPECT_TRUE(Contains(why, "write error")) << why;
}

// ---------------------------------------------------------------------------------------------
// Errors: one test per class, each checks the line number and a specific phrase.

TEST(SdpaReaderErrors, MissingHeader) {
  ExpectReadError("", 1, "unexpected end of file: missing m");
  ExpectReadError("\"only a comment\"\n* and another\n\n", 4, "missing m");
}

TEST(SdpaReaderErrors, TruncatedHeader) {
  ExpectReadError("2\n", 2, "missing nblocks");
  ExpectReadError("2\n2\n", 3, "missing block sizes");
  ExpectReadError("2\n2\n2 -2\n", 4, "objective vector c has 0 of 2 entries");
}

TEST(SdpaReaderErrors, NonIntegerCounts) {
  ExpectReadError("2.5\n1\n1\n1 1\n", 1, "m (number of constraint matrices) must be an integer");
  ExpectReadError("abc\n1\n1\n1\n", 1, "got 'abc'");
  ExpectReadError("* c\n2\nx\n1\n1 1\n", 3, "nblocks (number of blocks) must be an integer");
  ExpectReadError("2\n1e0\n1\n1 1\n", 2, "must be an integer, got '1e0'");
  ExpectReadError("2 3\n1\n1\n1 1\n", 1, "unexpected '3' after m");
}

TEST(SdpaReaderErrors, NonPositiveCounts) {
  ExpectReadError("-1\n1\n1\n", 1, "m must be >= 0, got -1");
  ExpectReadError("1\n0\n1\n1\n", 2, "nblocks must be >= 1, got 0");
  ExpectReadError("1\n-3\n1\n1\n", 2, "nblocks must be >= 1, got -3");
}

TEST(SdpaReaderErrors, BlockSizeZero) {
  ExpectReadError("1\n2\n2 0\n1\n", 3, "block size 0 for block 2");
}

TEST(SdpaReaderErrors, WrongNumberOfBlockSizes) {
  ExpectReadError("1\n3\n2 2\n1\n", 3, "expected 3 block sizes, found 2");
  ExpectReadError("1\n1\n2 2\n1\n", 3, "expected 1 block sizes, found 2");
  ExpectReadError("1\n2\n2 x 2\n1\n", 3, "found 1 before 'x'");
  ExpectReadError("1\n1\n2.0\n1\n", 3, "size of block 1 must be an integer");
}

TEST(SdpaReaderErrors, MissingObjectiveEntries) {
  ExpectReadError("3\n1\n2\n1 2\n", 5, "objective vector c has 2 of 3 entries");
  ExpectReadError("3\n1\n2\n1\n\n2\n", 7, "c has 2 of 3");
  ExpectReadError("1\n1\n2\n1 2\n", 4, "more than m = 1 entries");
  ExpectReadError("2\n1\n2\n1 x\n", 4, "c[2] must be a number, got 'x'");
}

TEST(SdpaReaderErrors, MalformedEntryLine) {
  ExpectReadError(WithEntries("0 1 1 1 1.0\n1 1 1 1\n"), 6, "expected 5 fields");
  ExpectReadError(WithEntries("0 1 1 1 1.0 7\n"), 5, "found 6");
  ExpectReadError(WithEntries("1 1 1 x 1.0\n"), 5, "column index j must be an integer, got 'x'");
  ExpectReadError(WithEntries("1 1 1.5 1 2\n"), 5, "row index i must be an integer, got '1.5'");
  ExpectReadError(WithEntries("1 1 1 1 abc\n"), 5, "entry value must be a number, got 'abc'");
  ExpectReadError(WithEntries("1 1 1 1 1.0e\n"), 5, "got '1.0e'");
  ExpectReadError(WithEntries("1 1 1 1 0x10\n"), 5, "got '0x10'");
  ExpectReadError(WithEntries("1 1 1 1 +-1\n"), 5, "got '+-1'");
  ExpectReadError(WithEntries("\"late comment\"\n"), 5, "expected 5 fields");
}

TEST(SdpaReaderErrors, MatrixNumberOutOfRange) {
  ExpectReadError(WithEntries("0 1 1 1 1\n3 1 1 1 1\n"), 6, "matno 3 out of range [0, 2]");
  ExpectReadError(WithEntries("-1 1 1 1 1\n"), 5, "matno -1 out of range");
}

TEST(SdpaReaderErrors, BlockNumberOutOfRange) {
  ExpectReadError(WithEntries("1 0 1 1 1\n"), 5, "blkno 0 out of range [1, 2]");
  ExpectReadError(WithEntries("1 3 1 1 1\n"), 5, "blkno 3 out of range [1, 2]");
}

TEST(SdpaReaderErrors, IndexOutOfRange) {
  ExpectReadError(WithEntries("1 1 3 1 1\n"), 5, "entry (3,1) outside block 1 of order 2");
  ExpectReadError(WithEntries("1 1 1 0 1\n"), 5, "entry (1,0) outside block 1");
  ExpectReadError(WithEntries("1 2 3 3 1\n"), 5, "entry (3,3) outside block 2 of order 2");
  ExpectReadError(WithEntries("1 1 1 99999999999999999999 1\n"), 5,
                  "integer '99999999999999999999' out of range for column index j");
}

TEST(SdpaReaderErrors, OffDiagonalEntryInDiagonalBlock) {
  ExpectReadError(WithEntries("1 1 1 2 1\n1 2 1 2 1.0\n"), 6,
                  "off-diagonal entry (1,2) in diagonal block 2");
}

TEST(SdpaReaderErrors, NonFiniteValues) {
  ExpectReadError(WithEntries("1 1 1 1 nan\n"), 5, "non-finite value 'nan' for entry value");
  ExpectReadError(WithEntries("1 1 1 1 -Infinity\n"), 5, "non-finite value '-Infinity'");
  ExpectReadError(WithEntries("1 1 1 1 1e999\n"), 5, "non-finite value '1e999'");
  ExpectReadError(WithEntries("1 1 1 1 -1.0D+400\n"), 5, "non-finite value '-1.0D+400'");
  ExpectReadError(WithEntries("1 1 1 1 1e99999999999999999999999\n"), 5, "non-finite");
  ExpectReadError("2\n1\n2\n1 inf\n", 4, "non-finite value 'inf' for c[2]");
  ExpectReadError("2\n1\n2\nNaN 1\n", 4, "non-finite value 'NaN' for c[1]");
  ExpectReadError("2\n1\n2\n1 1\n1 1 nan 1 1\n", 5, "non-finite value 'nan' for row index i");
}

TEST(SdpaReaderErrors, HugeSizes) {
  ExpectReadError("10000001\n1\n1\n", 1, "m = 10000001 is too large");
  ExpectReadError("99999999999999999999\n1\n1\n", 1, "out of range");
  ExpectReadError("1\n2000000\n1\n", 2, "nblocks = 2000000 is too large");
  ExpectReadError("1\n2\n-600000 -600000\n1\n", 3, "total matrix order exceeds");
  ExpectReadError("1\n1\n100001\n1\n", 3, "size of block 1 = 100001 is too large");
  ExpectReadError("1\n1\n-9223372036854775808\n1\n", 3, "is too large");
  // The largest allowed m with a short objective fails fast without allocating for m.
  ExpectReadError("10000000\n1\n1\n1 2 3\n", 5, "c has 3 of 10000000 entries");
}

TEST(SdpaReaderErrors, FileCannotBeOpened) {
  SdpaError error;
  EXPECT_FALSE(ReadSdpa("/nonexistent-dir/missing.dat-s", &error).has_value());
  EXPECT_TRUE(Contains(error.message, "cannot open '/nonexistent-dir/missing.dat-s'"))
      << error.message;
}

TEST(SdpaReaderErrors, DirectoryIsNotAFile) {
  SdpaError error;
  EXPECT_FALSE(ReadSdpa(::testing::TempDir(), &error).has_value());
  EXPECT_TRUE(Contains(error.message, ::testing::TempDir())) << error.message;
}

TEST(SdpaReaderErrors, GarbageBytes) {
  ExpectReadError(std::string("\xff\xfe\x00\x01garbage\n", 12), 1, "got '\\xff\\xfe\\x00\\x01");
  ExpectReadError(WithEntries("0 1 1 1 1\n\x80\x81 \xc3\x28 1 1 1\n"), 6,
                  "matno must be an integer, got '\\x80\\x81'");
  // An embedded NUL must not act as an exponent marker or terminator.
  ExpectReadError(WithEntries(std::string("1 1 1 1 1\0" "5\n", 12)), 5, "got '1\\x005'");
  std::mt19937 rng(12345);
  std::string noise(4096, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xff);
  noise[0] = '\x01';  // not a comment line
  SdpaError error;
  EXPECT_FALSE(ReadText(noise, &error).has_value());
  EXPECT_TRUE(Contains(error.message, std::string(kName) + ": line ")) << error.message;
}

// A stream whose buffer fails after the first few bytes.
class FailingBuf : public std::streambuf {
 protected:
  int_type underflow() override {
    if (served_) throw std::runtime_error("disk on fire");
    served_ = true;
    setg(text_, text_, text_ + 4);
    return traits_type::to_int_type(text_[0]);
  }

 private:
  char text_[5] = "2\n1\n";
  bool served_ = false;
};

TEST(SdpaReaderErrors, StreamReadError) {
  FailingBuf buf;
  std::istream in(&buf);
  SdpaError error;
  EXPECT_FALSE(ReadSdpa(in, kName, &error).has_value());
  EXPECT_TRUE(Contains(error.message, "line 3: read error")) << error.message;
}

// ---------------------------------------------------------------------------------------------
// Robustness: truncated and mutated inputs never crash and always explain themselves.

void ExpectCoherent(const std::string& text) {
  SdpaError error;
  const auto p = ReadText(text, &error);
  if (p) {
    std::string why;
    EXPECT_TRUE(p->Validate(&why)) << why;
  } else {
    EXPECT_TRUE(Contains(error.message, kName)) << error.message;
  }
}

TEST(SdpaReaderRobustness, EveryTruncationIsHandled) {
  const std::string text = WithEntries("0 1 1 2 1.5\n1 2 2 2 -3\n2 1 2 2 4\n");
  const size_t objective_start = text.find("1 1\n");
  for (size_t cut = 0; cut <= text.size(); ++cut) {
    const std::string prefix = text.substr(0, cut);
    SCOPED_TRACE(cut);
    ExpectCoherent(prefix);
    if (cut < objective_start + 2) {
      SdpaError error;
      EXPECT_FALSE(ReadText(prefix, &error).has_value());
      EXPECT_TRUE(Contains(error.message, ": line ")) << error.message;
    }
  }
}

TEST(SdpaReaderRobustness, RandomMutationsAreHandled) {
  const std::string base =
      "\"fuzz seed\"\n3\n3\n{2, -3, 1}\n1.0 -2.5 3e-1\n0 1 1 2 1.5\n1 2 3 3 -3\n2 1 2 2 4\n"
      "3 3 1 1 1.0D+00\n";
  std::mt19937 rng(2024);
  static constexpr char kAlphabet[] = "0123456789 \n-+.eEdD,{}()\"*nanif\x00\xff";
  const std::string alphabet(kAlphabet, sizeof(kAlphabet) - 1);
  for (int iter = 0; iter < 3000; ++iter) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const size_t pos = rng() % text.size();
      const char ch = alphabet[rng() % alphabet.size()];
      switch (rng() % 3) {
        case 0: text[pos] = ch; break;
        case 1: text.insert(text.begin() + static_cast<std::ptrdiff_t>(pos), ch); break;
        default: text.erase(pos, 1); break;
      }
    }
    ExpectCoherent(text);
  }
}

}  // namespace
}  // namespace certigeo::sdp
