#include "wip/io.h"

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <unistd.h>

#include <gmock/gmock.h>

#include "test_utilities/matchers.h"

namespace wip {
namespace {

TEST(CsvTable, NumbersRoundTripExactlyInTheirShortestForm) {
  CsvTable t({"x", "y", "z"}, {"provenance line"});
  t.AddRow({0.1, 1.0 / 3.0, 5e-324});
  const std::string s = t.ToString();
  EXPECT_EQ(s, "# provenance line\nx,y,z\n0.1,0.3333333333333333,5e-324\n");
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);
  // Every double reads back as itself: random bit patterns, the extremes, and their neighbours.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) {
    double v;
    const std::uint64_t bits = rng();
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    ASSERT_EQ(std::strtod(FormatNumber(v).c_str(), nullptr), v) << FormatNumber(v);
  }
  for (double v : {DBL_MAX, -DBL_MAX, DBL_MIN, DBL_TRUE_MIN, std::nextafter(1.0, 2.0), 0.0, -0.0}) {
    EXPECT_EQ(std::strtod(FormatNumber(v).c_str(), nullptr), v) << FormatNumber(v);
  }
}

// The streamed table: the same text as CsvTable for the same rows, and nothing at the target
// until Commit.
TEST(TableWriter, StreamsTheSameCsvAsCsvTableAndAppearsOnlyOnCommit) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "wip_table_writer_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "t.csv").string();
  CsvTable table({"a", "b"}, {"made by a test"});
  {
    TableWriter w(path, {"a", "b"}, {"made by a test"});
    for (int i = 0; i < 1000; ++i) {
      const std::vector<double> row = {i * 0.1, std::sqrt(i + 0.5)};
      w.AddRow(row);
      table.AddRow(row);
    }
    EXPECT_FALSE(fs::exists(path));
    w.Commit();
  }
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, table.ToString());
  // A writer destroyed without Commit (an error, an interrupt) leaves no file and no temporary.
  {
    TableWriter w((dir / "lost.csv").string(), {"a"});
    w.AddRow({1.0});
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

// NumPy's .npy format 1.0, read back by hand: the magic, a header that ends on a 64-byte boundary
// naming the columns as '<f8' fields and the row count, then the rows' doubles bit for bit.
TEST(TableWriter, WritesNpyAStructuredArrayOfTheColumnsBitForBit) {
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / "wip_table_writer_test.npy";
  fs::remove(path);
  EXPECT_EQ(TableWriter::FormatOf(path.string()), TableWriter::Format::kNpy);
  EXPECT_EQ(TableWriter::FormatOf("x.csv"), TableWriter::Format::kCsv);
  std::vector<std::array<double, 3>> rows;
  {
    TableWriter w(path.string(), {"tau", "alpha", "mode"});
    for (int i = 0; i < 257; ++i) {
      rows.push_back({i * 0.01, std::sin(i * 0.37), -1.0});
      w.AddRow(rows.back().data());
    }
    w.Commit();
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t header = static_cast<unsigned char>(bytes[8]) + 256 * static_cast<unsigned char>(bytes[9]);
  EXPECT_EQ((10 + header) % 64, 0u);
  const std::string dict = bytes.substr(10, header);
  EXPECT_THAT(dict, ::testing::HasSubstr("'descr': [('tau', '<f8'), ('alpha', '<f8'), ('mode', '<f8'), ]"));
  EXPECT_THAT(dict, ::testing::HasSubstr("'shape': (                 257,)"));
  EXPECT_EQ(dict.back(), '\n');
  ASSERT_EQ(bytes.size(), 10 + header + rows.size() * 3 * sizeof(double));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t c = 0; c < 3; ++c) {
      double v;
      std::memcpy(&v, bytes.data() + 10 + header + (i * 3 + c) * sizeof(double), sizeof v);
      ASSERT_EQ(v, rows[i][c]) << i << "," << c;
    }
  }
  fs::remove(path);
}

TEST(CsvTable, RowWidthMustMatchTheHeader) {
  CsvTable t({"x", "y"});
  EXPECT_THROW(t.AddRow({1.0}), std::logic_error);
}

TEST(WriteFileAtomically, LeavesNoTemporaryBehind) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "wip_io_test";
  fs::create_directories(dir);
  const std::string path = (dir / "a.csv").string();
  WriteFileAtomically(path, "hello\n");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "hello\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomically((dir / "missing" / "b.csv").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

// Whether `tex` is plain text for LaTeX's text mode: every backslash starts one of TexText's
// escapes, no other special of TeX is bare, and every byte is printable ASCII or a T1 letter in
// UTF-8 (U+00C0 to U+00FF less the signs U+00D7 and U+00F7).
::testing::AssertionResult IsPlainTex(const std::string& tex) {
  static const char* kEscapes[] = {"\\_", "\\&", "\\%", "\\#", "\\$", "\\{", "\\}",
                                   "\\textasciicircum{}", "\\textasciitilde{}", "\\textbackslash{}"};
  for (size_t i = 0; i < tex.size();) {
    const auto byte = static_cast<unsigned char>(tex[i]);
    if (tex[i] == '\\') {
      size_t n = 0;
      for (const char* e : kEscapes) {
        if (tex.compare(i, std::strlen(e), e) == 0) n = std::strlen(e);
      }
      if (n == 0) return ::testing::AssertionFailure() << "a command at " << i << " of '" << tex << "'";
      i += n;
    } else if (std::strchr("_&%#${}^~", tex[i]) != nullptr) {
      return ::testing::AssertionFailure() << "a bare '" << tex[i] << "' at " << i << " of '" << tex << "'";
    } else if (byte >= 0x20 && byte < 0x7f) {
      ++i;
    } else if (byte == 0xC3 && i + 1 < tex.size() && static_cast<unsigned char>(tex[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(tex[i + 1]) <= 0xBF && tex[i + 1] != '\x97' &&
               tex[i + 1] != '\xB7') {
      i += 2;
    } else {
      return ::testing::AssertionFailure() << "byte " << static_cast<int>(byte) << " at " << i;
    }
  }
  return ::testing::AssertionSuccess();
}

// Issue 30: a study's title reached LaTeX as it was (\input{/etc/hostname} read that file into the
// PDF, \loop\iftrue\repeat hung pdflatex, a newline or a stray byte made it fail). Whatever the
// string, TexText gives plain text: the fuzz campaign's strings, and random bytes.
TEST(TexText, AnyStringComesOutAsPlainTextThatRunsNoTexCode) {
  EXPECT_EQ(TexText("\\input{/etc/hostname}"), "\\textbackslash{}input\\{/etc/hostname\\}");
  EXPECT_EQ(TexText("\\loop\\iftrue\\repeat"),
            "\\textbackslash{}loop\\textbackslash{}iftrue\\textbackslash{}repeat");
  EXPECT_EQ(TexText("% & # $ _ } ~ ^ \\"),
            "\\% \\& \\# \\$ \\_ \\} \\textasciitilde{} \\textasciicircum{} \\textbackslash{}");
  EXPECT_EQ(TexText("a\nb\tc\rd"), "a b c d");  // a newline would end a % comment or a paragraph
  EXPECT_EQ(TexText("M\xC3\xBCller \xC3\x97 \xE2\x82\xAC \xFF"), "M\xC3\xBCller ? ? ?");
  EXPECT_EQ(TexText("<a|b>"), "<a|b>");
  std::mt19937 rng(30);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 40);
  for (int i = 0; i < 5000; ++i) {
    std::string s(static_cast<size_t>(length(rng)), '\0');
    for (char& ch : s) ch = static_cast<char>(byte(rng));
    ASSERT_TRUE(IsPlainTex(TexText(s)));
  }
}

// Issue 30: a 5000-byte name, or a /proc path (a directory that passes the access check, a file
// that looks regular), failed only when written (exit 1). They are bad input, refused up front
// naming the field.
TEST(RequireWritableFile, ATooLongOrUncreatablePathIsRefusedNamingTheField) {
  namespace fs = std::filesystem;
  EXPECT_INVALID_ARGUMENT(RequireWritableFile("out", std::string(5000, 'a') + ".csv"), "out",
                          "too long", "5004 bytes", "allowed");
  EXPECT_INVALID_ARGUMENT(RequireWritableFile("latex", "/tmp/" + std::string(300, 'b')), "latex",
                          "too long");
  // (As root /proc passes the access check and the probe refuses it; as a user, the check does.)
  EXPECT_INVALID_ARGUMENT(RequireWritableFile("out", "/proc/version"), "out", "allowed");
  EXPECT_INVALID_ARGUMENT(RequireWritableFile("history", "/proc/wip-history.csv"), "history",
                          "allowed");
  const fs::path dir = fs::temp_directory_path() / ("wip_io_probe_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RequireWritableFile("out", (dir / "x.csv").string());  // a good path passes, and leaves nothing
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wip
