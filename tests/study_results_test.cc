// ComputeStudy (study_results.h): typed results a section, each quantity computed once and read
// by every section that shows it; the key numbers are fields of the results.
#include "wip/study_results.h"

#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "wip/study.h"

namespace wip {
namespace {

// A small study: the paper's preset first, then physical (scaled gains), few points, no tuning.
Study SmallStudy() {
  Study s = PaperStudy();
  s.presets = {Preset::kPaper, Preset::kPhysical};
  s.portrait_tilts = {0.5};
  s.eps_table = {0.0, 0.2};
  s.map_points = 11;
  s.soft_tau = 2000.0;
  s.tuning = false;
  return s;
}

const StudyResults& Results() {
  static const StudyResults r = ComputeStudy(SmallStudy(), 2);
  return r;
}

TEST(ComputeStudy, EverySectionIsFilledAndProgressCountsThem) {
  std::vector<size_t> done;
  Study s = SmallStudy();
  s.presets = {Preset::kPaper};
  const StudyResults r = ComputeStudy(s, 1, [&](size_t d, size_t total) {
    EXPECT_EQ(total, 11u);
    done.push_back(d);
  });
  EXPECT_EQ(done, (std::vector<size_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(r.model.presets.size(), 3u);
  EXPECT_EQ(r.flat.presets.size(), 1u);
  EXPECT_TRUE(r.soft.has_value());
  EXPECT_FALSE(r.tuning.has_value());  // [tuning] disabled
  EXPECT_EQ(r.claims.size(), 14u);  // the digital loop's section adds none (issue 27)
  EXPECT_TRUE(r.digital.has_value());
  EXPECT_EQ(r.pid.rows.size(), 1 + s.pid_k3_rows.size());
  // The continuation section: every run found its start at the paper's parameters.
  for (const ContinuationRun* run :
       {&r.continuation.equilibria_k3, &r.continuation.fold_curve, &r.continuation.hopf_curve,
        &r.continuation.cycles_flat, &r.continuation.cycles_incline, &r.continuation.stick_slip}) {
    EXPECT_TRUE(run->branch.has_value()) << run->message;
  }
}

TEST(ComputeStudy, SectionsShareWhatAnotherComputed) {
  const StudyResults& r = Results();
  // The study's eps is in the eps table: the loop at eps is that row's, for every preset.
  for (const InclinePreset& ip : r.incline.presets) {
    EXPECT_EQ(ip.at_eps.area, ip.by_eps[1].area);
    EXPECT_EQ(ip.at_eps.curve, ip.by_eps[1].curve);
  }
  // The claims' loop is the paper preset's; the compared table's cycle for the main preset is the
  // soft section's, and its linearization the PID section's (scale 1).
  EXPECT_EQ(r.incline.paper_loop.curve, r.incline.presets[0].at_eps.curve);
  EXPECT_EQ(r.compared.presets[0].cycle.period, r.soft->cycle.period);
  EXPECT_EQ(r.compared.presets[0].cycle.switch_times, r.soft->cycle.switch_times);
  EXPECT_EQ(r.compared.presets[0].linearization.roots, r.pid.linearization.roots);
  // physical runs at the gains / rho.
  EXPECT_DOUBLE_EQ(r.flat.presets[1].k1, r.study.k1 / r.study.rho);
  EXPECT_DOUBLE_EQ(r.compared.presets[1].pid_gains[2], r.study.pid_gains[2] / r.study.rho);
}

TEST(KeyNumbers, AreTheResultsFieldsInTheReportsOrder) {
  const StudyResults& r = Results();
  const auto keys = KeyNumbers(r);
  std::map<std::string, double> k(keys.begin(), keys.end());
  EXPECT_EQ(keys.front().first, "k1_threshold_paper");
  EXPECT_EQ(keys.back().first, "equilibria_undecided_cells");
  EXPECT_EQ(k.at("k1_threshold_physical"), CoefficientsOf(r.model, Preset::kPhysical).k1_threshold);
  EXPECT_EQ(k.at("flat_separatrix_area"), r.flat.presets[0].separatrix.area);
  EXPECT_EQ(k.at("incline_loop_area"), r.incline.presets[0].at_eps.area);
  EXPECT_EQ(k.at("pid_k3_max"), r.pid.conditions.k3_max);
  EXPECT_EQ(k.at("soft_cycle_period"), r.soft->cycle.period);
  EXPECT_EQ(k.at("symbolic_checks"), r.errata.checks);
  EXPECT_EQ(k.count("tune_decay_optimum"), 0u);  // no tuning in this study
  const Certification& f = r.flat.certification;
  EXPECT_GE(k.at("equilibria_certified_roots"), static_cast<double>(f.certified_roots));
}

}  // namespace
}  // namespace wip
