// ParallelFor's cooperative cancellation (issue 17): a progress callback that requests it stops the
// loop, Basin and Tune with wip::cancelled, clears the request, and leaves other threads alone.
// DistributedFor over ranks (issue 14 item 4), the ranks simulated by threads.
#include "wip/parallel.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "wip/basin.h"
#include "wip/error.h"
#include "wip/model.h"
#include "wip/sweep.h"
#include "wip/tuning.h"

namespace wip {
namespace {

const Model kModel(Params(10.0, 0.2), Preset::kPaper);

TEST(ParallelFor, ACancelFromProgressStopsTheLoopAndThrowsCancelled) {
  std::atomic<size_t> ran{0};
  auto slow = [&](size_t) {
    ran.fetch_add(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  EXPECT_THROW(ParallelFor(100000, 2, slow, [](size_t, size_t) { RequestCancel(); }), cancelled);
  EXPECT_LT(ran.load(), 1000u);   // stopped after the first progress report (100 ms)
  EXPECT_FALSE(CancelRequested());  // the request is consumed
  ran = 0;
  ParallelFor(10, 2, slow, [](size_t, size_t) {});  // the next loop runs normally
  EXPECT_EQ(ran.load(), 10u);
}

TEST(ParallelFor, ARequestOnAnotherThreadDoesNotCancelThisOne) {
  std::thread other([] { RequestCancel(); });
  other.join();
  std::atomic<size_t> ran{0};
  ParallelFor(20, 2, [&](size_t) { ran.fetch_add(1); }, [](size_t, size_t) {});
  EXPECT_EQ(ran.load(), 20u);
}

TEST(ParallelFor, AnErrorOfTheBodyWinsOverACancel) {
  // The cancel is requested once some work is done, by when item 0 has thrown.
  try {
    ParallelFor(
        1000, 2,
        [](size_t i) {
          if (i == 0) throw std::runtime_error("body");
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        },
        [](size_t done, size_t) {
          if (done > 0) RequestCancel();
        });
    ADD_FAILURE() << "nothing was thrown";
  } catch (const cancelled&) {
    ADD_FAILURE() << "the cancel won over the body's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "body");
  }
  EXPECT_FALSE(CancelRequested());
}

TEST(ParallelFor, AThrowingProgressCallbackStopsTheWorkAndIsRethrownAfterTheJoins) {
  std::atomic<size_t> ran{0};
  int calls = 0;
  try {
    ParallelFor(
        100000, 2,
        [&](size_t) {
          ran.fetch_add(1);
          std::this_thread::sleep_for(std::chrono::microseconds(100));
        },
        [&](size_t, size_t) {
          if (++calls == 2) throw std::runtime_error("callback");
        });
    ADD_FAILURE() << "nothing was thrown";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "callback");
  }
  EXPECT_LT(ran.load(), 100000u);  // stopped early, not std::terminate'd, not run to the end
}

TEST(Basin, ALongGridIsCancelledFromItsProgressCallback) {
  BasinOptions o;
  // Minutes of work uncancelled, in short rows: a cancel waits for at most a row of 20 runs
  // per thread, also under the sanitizers.
  o.alpha_points = 20;
  o.alpha_dot_points = 10000;
  o.threads = 2;
  const auto start = std::chrono::steady_clock::now();
  int calls = 0;
  EXPECT_THROW(Basin(kModel, ControllerWith({1.5, 0.05, 0.0, 0.0}), o,
                     [&](size_t, size_t) {
                       if (++calls == 3) RequestCancel();
                     }),
               cancelled);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
  EXPECT_FALSE(CancelRequested());
}

TEST(Tune, IsCancelledFromItsProgressCallback) {
  TuneOptions o;
  o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.01, 2.0}, {Parameter::kK3, 0.0, 1.0}};
  size_t seen = 0;
  EXPECT_THROW(Tune(kModel, ControllerWith(kPaperPidGains), o,
                    [&](size_t done, size_t) {
                      seen = done;
                      if (done == 5) RequestCancel();
                    }),
               cancelled);
  EXPECT_EQ(seen, 5u);  // no evaluation after the request: not even the local phase's
  EXPECT_FALSE(CancelRequested());
}

// Ranks simulated by threads of this process: AllGather waits until every rank has passed its
// bytes, as MPI_Allgatherv does.
class ThreadRanks {
 public:
  explicit ThreadRanks(int size) : size_(size), slots_(size) {}
  int size() const { return size_; }
  std::vector<std::string> AllGather(int rank, const std::string& mine) {
    std::unique_lock<std::mutex> lock(mutex_);
    slots_[rank] = mine;
    const long generation = generation_;
    if (++arrived_ == size_) {
      result_ = slots_;
      arrived_ = 0;
      ++generation_;
      changed_.notify_all();
    } else {
      changed_.wait(lock, [&] { return generation_ != generation; });
    }
    return result_;
  }

 private:
  int size_;
  std::vector<std::string> slots_, result_;
  int arrived_ = 0;
  long generation_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
};

class ThreadRank : public Distribution {
 public:
  ThreadRank(ThreadRanks* ranks, int rank) : ranks_(ranks), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return ranks_->size(); }
  std::vector<std::string> AllGather(const std::string& mine) override {
    return ranks_->AllGather(rank_, mine);
  }

 private:
  ThreadRanks* ranks_;
  int rank_;
};

// f() on `size` simulated ranks, each thread with its rank installed; the results by rank.
template <class F>
auto OnRanks(int size, F f) {
  ThreadRanks ranks(size);
  std::vector<decltype(f())> results(size);
  std::vector<std::thread> threads;
  for (int r = 0; r < size; ++r) {
    threads.emplace_back([&, r] {
      ThreadRank rank(&ranks, r);
      SetDistribution(&rank);
      results[r] = f();
      SetDistribution(nullptr);
    });
  }
  for (auto& t : threads) t.join();
  return results;
}

TEST(DistributedFor, EveryRankEndsWithEveryIndexsResultComputedOnce) {
  for (int size : {1, 2, 3, 5}) {
    std::atomic<int> computed{0};
    const auto results = OnRanks(size, [&] {
      std::vector<double> v(11, -1.0);
      std::vector<std::vector<int>> lists(11);
      DistributedFor(
          v.size(), 2,
          [&](size_t i) {
            ++computed;
            v[i] = 1.0 / (i + 1);
            lists[i].assign(i, static_cast<int>(i));
          },
          [&](size_t i, Archive& ar) {
            ar(v[i]);
            ar(lists[i]);
          });
      return std::make_pair(v, lists);
    });
    EXPECT_EQ(computed.load(), 11) << size << " ranks";
    for (const auto& [v, lists] : results) {
      for (size_t i = 0; i < v.size(); ++i) {
        EXPECT_EQ(v[i], 1.0 / (i + 1)) << size << " ranks, index " << i;
        EXPECT_EQ(lists[i], std::vector<int>(i, static_cast<int>(i)));
      }
    }
  }
}

TEST(DistributedFor, MoreRanksThanIndicesLeaveSomeRanksIdle) {
  const auto results = OnRanks(4, [] {
    std::vector<int> v(2, 0);
    DistributedFor(v.size(), 1, [&](size_t i) { v[i] = static_cast<int>(i) + 7; },
                   [&](size_t i, Archive& ar) { ar(v[i]); }, [](size_t done, size_t total) {
                     EXPECT_LE(done, total);
                   });
    return v;
  });
  for (const auto& v : results) EXPECT_EQ(v, (std::vector<int>{7, 8}));
}

TEST(DistributedFor, AnErrorOnOneRankIsThrownOnEveryRank) {
  const auto results = OnRanks(3, [] {
    try {
      DistributedFor(
          9, 1,
          [](size_t i) {
            if (i == 4) throw invalid_argument("k1", "k1 = 4 is refused");
          },
          [](size_t, Archive&) {});
    } catch (const invalid_argument& e) {
      return std::string(e.field()) + ": " + e.what();
    }
    return std::string("nothing thrown");
  });
  for (const std::string& r : results) EXPECT_EQ(r, "k1: k1 = 4 is refused");
}

TEST(DistributedFor, ANestedLoopRunsOnItsRankAlone) {
  // Distributed, the inner loop would wait on the other rank's and give its half: 3 is all of it.
  const auto results = OnRanks(2, [&] {
    std::vector<int> v(4, 0);
    DistributedFor(
        v.size(), 1,
        [&](size_t i) {
          std::vector<int> inner(3, 0);
          DistributedFor(inner.size(), 1, [&](size_t j) { inner[j] = 1; },
                         [&](size_t j, Archive& ar) { ar(inner[j]); });
          v[i] = inner[0] + inner[1] + inner[2];
        },
        [&](size_t i, Archive& ar) { ar(v[i]); });
    return v;
  });
  for (const auto& v : results) EXPECT_EQ(v, (std::vector<int>{3, 3, 3, 3}));
}

TEST(DistributedFor, ABasinOnThreeRanksIsTheSingleProcessBasin) {
  // 40 rows: blocks on every rank (the blocks are sized by ranks x threads), each placed back at
  // its rows' offset in every rank's grid.
  BasinOptions o;
  o.alpha_points = 40;
  o.alpha_dot_points = 40;
  o.threads = 1;
  const Controller c = ControllerWith({1.5, 0.05, 0.0, 0.0});
  const BasinSummary one = Basin(kModel, c, o);
  for (const BasinSummary& s : OnRanks(3, [&] { return Basin(kModel, c, o); })) {
    EXPECT_TRUE(s.fates == one.fates);
    EXPECT_EQ(s.rhs_evaluations, one.rhs_evaluations);
    EXPECT_EQ(s.message, one.message);
  }
}

TEST(DistributedFor, ASweepOnTwoRanksIsTheSingleProcessSweep) {
  SweepOptions o;
  o.parameter = Parameter::kEps;
  o.from = 0.0;
  o.to = 0.3;
  o.steps = 5;
  o.threads = 1;
  const Model m(Params(10.0, 0.2), Preset::kPhysicalL);
  const Controller c = ControllerWith({1.5, 0.0, 0.0, 0.0});
  const SweepSummary one = Sweep(m, c, o);
  for (const SweepSummary& s : OnRanks(2, [&] { return Sweep(m, c, o); })) {
    ASSERT_EQ(s.rows.size(), one.rows.size());
    for (size_t i = 0; i < s.rows.size(); ++i) {
      const auto &a = s.rows[i].equilibria, &b = one.rows[i].equilibria;
      ASSERT_EQ(a.size(), b.size()) << i;
      for (size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].alpha, b[k].alpha);
        EXPECT_EQ(a[k].type, b[k].type);
        EXPECT_TRUE(a[k].eigenvalues == b[k].eigenvalues);
        EXPECT_EQ(a[k].certified, b[k].certified);
      }
    }
    EXPECT_EQ(s.folds.size(), one.folds.size());
    EXPECT_EQ(s.message, one.message);
  }
}

}  // namespace
}  // namespace wip
