// The statistics of a fit's residuals (identify_internal.h): the RMS of each signal and the
// Ljung-Box whiteness test, none of them where the residuals are not finite; the termination they
// allow; and the sigma of each signal the residuals are divided by.
#include <algorithm>
#include <cmath>
#include <optional>

#include <boost/math/distributions/chi_squared.hpp>
#include <fmt/format.h>

#include "identify/identify_internal.h"

namespace wip::identify_detail {
namespace {

const char* const kSignalNames[] = {"alpha", "beta", "alpha_dot", "beta_dot"};

// Ljung-Box Q = n (n + 2) sum_k r_k^2 / (n - k) of a residual series, and its chi^2(lags) p-value;
// none where the series is not finite.
std::optional<std::pair<double, double>> LjungBox(const std::vector<double>& x, int lags) {
  const size_t n = x.size();
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double c0 = 0.0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  double q = 0.0;
  for (int k = 1; k <= lags; ++k) {
    double ck = 0.0;
    for (size_t i = static_cast<size_t>(k); i < n; ++i) ck += (x[i] - mean) * (x[i - k] - mean);
    const double rk = c0 > 0 ? ck / c0 : 0.0;
    q += rk * rk / static_cast<double>(n - static_cast<size_t>(k));
  }
  q *= static_cast<double>(n) * static_cast<double>(n + 2);
  if (!std::isfinite(q) || !std::isfinite(c0)) return std::nullopt;
  const boost::math::chi_squared chi2(lags);
  return std::make_pair(q, boost::math::cdf(boost::math::complement(chi2, q)));
}

void Whiten(const std::vector<RunLog>& logs, const std::vector<std::array<double, 4>>& all,
            const IdentifyOptions& options, IdentifySummary* result) {
  Whiteness& w = result->whiteness;
  int tests = 0;
  double worst_p = 2.0;
  size_t row = 0;
  for (size_t li = 0; li < logs.size(); ++li) {
    const size_t n = logs[li].size();
    const int lags = std::min<int>(options.lags, std::max<int>(1, static_cast<int>(n / 5)));
    for (int k = 0; k < 2; ++k) {
      std::vector<double> x(n);
      for (size_t i = 0; i < n; ++i) x[i] = all[row + i][static_cast<size_t>(k)];
      const auto qp = LjungBox(x, lags);
      if (!qp) {  // a residual not finite: no test, and no verdict
        result->whiteness = Whiteness{};
        return;
      }
      ++tests;
      if (qp->second < worst_p) {
        worst_p = qp->second;
        w.statistic = qp->first;
        w.lags = lags;
        w.worst = logs.size() == 1 ? kSignalNames[k] : fmt::format("{}_{}", kSignalNames[k], li + 1);
      }
    }
    row += n;
  }
  w.p_value = std::min(1.0, worst_p * tests);
  w.passed = *w.p_value >= options.significance;
  if (!w.passed) {
    result->warnings.push_back(fmt::format(
        "the residuals of {} are not white (Ljung-Box Q = {:.4g} over {} lags, p = {:.3g}): the "
        "model does not explain the data", w.worst, *w.statistic, w.lags, *w.p_value));
  }
}

}  // namespace

void ResidualStatistics(const std::vector<RunLog>& logs, const std::vector<std::array<double, 4>>& all,
                        const IdentifyOptions& options, IdentifySummary* result) {
  for (size_t k = 0; k < 4; ++k) {
    double sum = 0.0;
    size_t n = 0, row = 0;
    for (const RunLog& log : logs) {
      const bool has = k < 2 || !(k == 2 ? log.alpha_dot : log.beta_dot).empty();
      for (size_t i = 0; has && i < log.size(); ++i) sum += all[row + i][k] * all[row + i][k];
      n += has ? log.size() : 0;
      row += log.size();
    }
    if (n == 0) continue;  // no log has the signal
    const double rms = std::sqrt(sum / static_cast<double>(n));
    result->residual_rms.push_back({kSignalNames[k], std::isfinite(rms) ? std::optional<double>(rms) : std::nullopt});
  }
  Whiten(logs, all, options, result);
}

FitTermination TerminationOf(FitTermination solver, const std::vector<std::array<double, 4>>& all) {
  std::array<double, 4> squares{};  // a signal's sum of squares overflows: its rms is no number
  for (const auto& row : all) {
    if (!std::isfinite(row[0]) || !std::isfinite(row[1])) return FitTermination::kFailure;
    for (size_t k = 0; k < 4; ++k) squares[k] += std::isnan(row[k]) ? 0.0 : row[k] * row[k];
  }
  for (double q : squares) {
    if (!std::isfinite(q)) return FitTermination::kFailure;
  }
  return solver;
}

double RoughSigma(const std::vector<const std::vector<double>*>& signals) {
  double sum = 0.0;
  size_t count = 0;
  for (const std::vector<double>* x : signals) {
    for (size_t i = 1; i + 1 < x->size(); ++i) {
      const double d2 = (*x)[i + 1] - 2.0 * (*x)[i] + (*x)[i - 1];
      sum += d2 * d2;
      ++count;
    }
  }
  if (count == 0) return 1.0;  // no such signal: its sigma is never used
  return std::max(std::sqrt(sum / (6.0 * static_cast<double>(count))), 1e-9);
}

std::array<double, 4> SigmaOf(const std::vector<std::array<double, 4>>& all,
                              const std::array<double, 4>& previous, bool robust) {
  std::array<double, 4> sigma = previous;
  for (int k = 0; k < 4; ++k) {
    std::vector<double> x;
    for (const auto& row : all) {
      if (!std::isnan(row[k])) x.push_back(row[k]);
    }
    if (x.size() < 2) continue;
    double s = 0.0;
    if (robust) {
      for (double& v : x) v = std::fabs(v);
      std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
      s = 1.4826 * x[x.size() / 2];
    } else {
      for (double v : x) s += v * v;
      s = std::sqrt(s / static_cast<double>(x.size()));
    }
    sigma[k] = std::max(s, 1e-12);
  }
  return sigma;
}

}  // namespace wip::identify_detail
