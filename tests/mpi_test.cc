// Across machines, on MPI (issue 14 item 4): `mpirun -n N wip basin|map|sweep|cycle` writes the
// same bytes as the single process, for N = 1, 2, 3; rank 0 alone writes and prints; bad input
// keeps its exit status. Label mpi (the sanitizer pass skips it: LeakSanitizer reports Open MPI's
// own allocations).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_utilities/run_cli.h"

namespace wip {
namespace {

using testing::ReadFile;
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_mpi_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct WipRun {
  int status;
  std::string out, err;
};

// `wip args` in `dir`, under `mpirun --oversubscribe -n ranks` when ranks > 0, else plain.
WipRun RunWip(const fs::path& dir, int ranks, const std::string& args,
              const std::string& env = "") {
  // Open MPI refuses root (CI) unless told; oversubscribed ranks should not spin on the cores.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
  const std::string launcher =
      ranks > 0 ? std::string(WIP_MPIEXEC) + " --oversubscribe -n " + std::to_string(ranks) + " "
                : "";
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = "cd " + dir.string() + " && " + (env.empty() ? "" : env + " ") +
                          launcher + WIP_CLI_PATH + " " + args + " >" + out.string() + " 2>" +
                          err.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  WipRun r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadFile(out), ReadFile(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}

// The files `names` and stdout of `args` without MPI, then under 1, 2 and 3 ranks: the same bytes.
void ExpectSameBytesOnEveryRankCount(const std::string& test, const std::string& args,
                                     const std::vector<std::string>& names) {
  const fs::path dir = TempDir(test);
  const WipRun plain = RunWip(dir, 0, args);
  ASSERT_EQ(plain.status, 0) << plain.err;
  std::vector<std::string> expected;
  for (const std::string& n : names) {
    expected.push_back(ReadFile(dir / n));
    ASSERT_FALSE(expected.back().empty()) << n;
    fs::remove(dir / n);
  }
  for (int ranks = 1; ranks <= 3; ++ranks) {
    const WipRun r = RunWip(dir, ranks, args);
    ASSERT_EQ(r.status, 0) << ranks << " ranks: " << r.err;
    EXPECT_EQ(r.out, plain.out) << ranks << " ranks: stdout differs";
    for (size_t k = 0; k < names.size(); ++k) {
      EXPECT_TRUE(ReadFile(dir / names[k]) == expected[k])
          << ranks << " ranks: " << names[k] << " differs";
      fs::remove(dir / names[k]);
    }
    // Rank 0 alone writes: nothing else is left in the directory (no temporaries of other ranks).
    EXPECT_TRUE(fs::is_empty(dir)) << ranks << " ranks left files";
  }
  fs::remove_all(dir.parent_path());
}

TEST(Mpi, BasinCsvIsByteIdenticalOnOneTwoAndThreeRanks) {
  ExpectSameBytesOnEveryRankCount(
      "basin", "basin --grid 40x40 --k1 1.5 --k2 0.5 --tau 50 --threads 1 --out basin.csv",
      {"basin.csv"});
}

TEST(Mpi, MapCsvAndBoundaryAreByteIdenticalOnOneTwoAndThreeRanks) {
  ExpectSameBytesOnEveryRankCount(
      "map",
      "map --x k1:-1:6:8 --y k2:-1:4:8 --threads 1 --out map.csv --boundary-out boundary.csv",
      {"map.csv", "boundary.csv"});
}

TEST(Mpi, MapOfBasinAreasIsByteIdenticalOnOneTwoAndThreeRanks) {
  // Every point's basin is a DistributedFor inside the map's: it runs on the point's rank alone.
  ExpectSameBytesOnEveryRankCount(
      "map_basin", "map --x k1:1:2:4 --y k2:0.1:0.5:4 --metric basin_area --threads 1 --out map.csv",
      {"map.csv"});
}

TEST(Mpi, SweepCsvIsByteIdenticalOnOneTwoAndThreeRanks) {
  ExpectSameBytesOnEveryRankCount("sweep",
                                  "sweep --param eps --from 0 --to 0.3 --steps 7 --model "
                                  "physical-l --threads 1 --out sweep.csv",
                                  {"sweep.csv"});
}

TEST(Mpi, CycleNoiseStatisticsAreByteIdenticalOnOneTwoAndThreeRanks) {
  ExpectSameBytesOnEveryRankCount(
      "cycle",
      "cycle --noise 1e-6 --runs 5 --noise-horizon 2000 --threads 1 --json "
      "--out cycle.csv",
      {"cycle.csv"});
}

TEST(Mpi, EveryRankComputesAShareOfTheRows) {
  // WIP_MPI_VERBOSE=1: each rank reports its share's bytes at the gather; on 2 ranks a 40x40 grid
  // gives each 20 rows, so each share is about half of the whole, neither empty nor all of it.
  const fs::path dir = TempDir("share");
  const WipRun r = RunWip(dir, 2, "basin --grid 40x40 --tau 5 --threads 1", "WIP_MPI_VERBOSE=1");
  ASSERT_EQ(r.status, 0) << r.err;
  for (int rank = 0; rank < 2; ++rank) {
    const std::string key = "wip: rank " + std::to_string(rank) + " of 2: share of ";
    const size_t at = r.err.find(key);
    ASSERT_NE(at, std::string::npos) << r.err;
    long long share = 0, total = 0;
    ASSERT_EQ(std::sscanf(r.err.c_str() + at + key.size(), "%lld bytes in %lld", &share, &total),
              2);
    EXPECT_GT(share, total / 3) << r.err;
    EXPECT_LT(share, 2 * total / 3) << r.err;
  }
  fs::remove_all(dir.parent_path());
}

TEST(Mpi, BadInputExitsTwoWithOneErrorLine) {
  const fs::path dir = TempDir("bad");
  const WipRun r = RunWip(dir, 2, "basin --grid 0x40 --out basin.csv");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find("wip: error:"), r.err.rfind("wip: error:")) << r.err;
  EXPECT_NE(r.err.find("--grid"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir.parent_path());
}

TEST(Mpi, OtherCommandsRunOnRankZeroAlone) {
  const fs::path dir = TempDir("rh");
  const WipRun plain = RunWip(dir, 0, "rh");
  const WipRun r = RunWip(dir, 3, "rh");
  EXPECT_EQ(r.status, plain.status);
  EXPECT_EQ(r.out, plain.out);
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace wip
