// Byte-reproducible output (issue 11 item 3): the wip executable run twice, in separate processes
// (so with different address randomisation, the hashes GiNaC orders terms by), writes the same
// bytes. The report's .tex and CSV files; `derive --all --latex` and `--json`.
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "test_utilities/matchers.h"
#include "test_utilities/run_cli.h"

namespace wip {
namespace {

using testing::ReadFile;
using testing::RunCli;
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("wip_reproducible_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

// The .tex and .csv files of a directory, by name.
std::set<std::string> TexAndCsvFiles(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".tex" || ext == ".csv") names.insert(e.path().filename().string());
  }
  return names;
}

TEST(Reproducible, TwoReportRunsWriteByteIdenticalTexAndCsvFiles) {
  const fs::path a = TempDir("report-a"), b = TempDir("report-b");
  // Different thread counts too: the results must not depend on them.
  const auto first = RunCli("report --out " + a.string() + " --threads 1");
  ASSERT_EQ(first.status, 0) << first.err;
  const auto second = RunCli("report --out " + b.string() + " --threads 2");
  ASSERT_EQ(second.status, 0) << second.err;
  const std::set<std::string> files = TexAndCsvFiles(a);
  EXPECT_EQ(files, TexAndCsvFiles(b));
  EXPECT_TRUE(files.count("report.tex"));
  EXPECT_GT(files.size(), 15u);
  for (const std::string& f : files) {
    const std::string text = ReadFile(a / f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_TRUE(text == ReadFile(b / f)) << f << " differs between two runs";
  }
  fs::remove_all(a.parent_path());
}

TEST(Reproducible, TwoDeriveAllRunsWriteByteIdenticalLatexAndJson) {
  const fs::path dir = TempDir("derive");
  fs::create_directories(dir);
  std::string json[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path tex = dir / ("derive" + std::to_string(run) + ".tex");
    const auto r = RunCli("derive --all --check-paper --json --latex " + tex.string());
    ASSERT_EQ(r.status, 0) << r.err;
    json[run] = r.out;
  }
  const std::string tex = ReadFile(dir / "derive0.tex");
  EXPECT_THAT(tex, ::testing::HasSubstr("\\section*{wip derive}"));
  EXPECT_TRUE(tex == ReadFile(dir / "derive1.tex")) << "the LaTeX differs between two runs";
  EXPECT_FALSE(json[0].empty());
  EXPECT_TRUE(json[0] == json[1]) << "the JSON differs between two runs";
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace wip
