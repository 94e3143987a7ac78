#include "wip/io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_utilities/matchers.h"

namespace wip {
namespace {

TEST(CsvTable, NumbersRoundTripExactly) {
  CsvTable t({"x", "y"}, {"provenance line"});
  t.AddRow({0.1, 1.0 / 3.0});
  const std::string s = t.ToString();
  EXPECT_EQ(s, "# provenance line\nx,y\n0.10000000000000001,0.33333333333333331\n");
  EXPECT_EQ(std::stod("0.33333333333333331"), 1.0 / 3.0);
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

}  // namespace
}  // namespace wip
