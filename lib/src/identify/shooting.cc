// The multiple-shooting problem of `wip identify` (shooting.h), the only file of identification
// that calls Ceres: each segment's residuals as a cost on Jets of the flow (flow.h), the solve,
// the robust loss's weights and the linearization at the solution; and ShootLog, the residuals
// and Jacobian of one segment for the tests.
//
// The integrator is Odeint's Runge-Kutta 4 on Jets, so the Jacobian is the exact derivative of
// the discrete flow.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "identify/identify_testing.h"
#include "identify/shooting.h"
#include "wip/limits.h"

namespace wip {
namespace identify_detail {
namespace {

constexpr int kStride = 16;                                  // Jet width of the dynamic autodiff
constexpr double kHuberScale = 1.345, kCauchyScale = 2.385;  // 95% efficiency at Gaussian noise

// Reports each Ceres iteration to the progress callback and aborts the solve once cancelled.
class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const Cancel* cancel) : cancel_(cancel) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (cancel_ == nullptr) return ceres::SOLVER_CONTINUE;
    ++cancel_->done;
    cancel_->Report();
    return cancel_->stop.load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const Cancel* cancel_;
};

// Ceres reports each residual block that fails to evaluate (a trial step whose trajectory left
// the finite numbers) as a glog warning on stderr; such steps are rejected and the fit goes on,
// and Ceres logs a failed evaluation as an ERROR, so the command's stderr keeps to its one-line
// errors: glog's threshold raised to FATAL (which aborts in any case).
void QuietCeres() {
  static const bool quiet = [] {
    FLAGS_minloglevel = std::max(FLAGS_minloglevel, 3);
    return true;
  }();
  (void)quiet;
}

// The residuals of one segment: samples [begin, end) of log `index` from its node, and where
// `defect` the continuity defect between the state reached at sample `end` and the next node.
struct SegmentCost {
  const Data* data;
  size_t index, begin, end;
  bool defect;

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const Layout& L = data->layout;
    const LogData& ld = data->logs[index];
    const RunLog& log = ld.log;
    const Values<T> v = Unpack(L, p[0]);
    Dynamics<T> d = MakeDynamics(L, v);
    Vec<T> y;
    for (int k = 0; k < kFullDim; ++k) y[k] = p[1][k];
    if (!L.integral) y[kIntegral] = T(0.0);
    d.t0 = log.time[begin];
    d.t1 = begin + 1 < log.size() ? log.time[begin + 1] : log.time[begin];
    if (L.replay) d.u0 = d.u1 = log.torque[begin];
    d.mode = InitialMode(d, y, log.time[begin]);
    if (d.mode == 0) y[kBetaDot] = T(0.0);
    const std::array<double, 4>& s = data->sigma;
    int out = 0;
    for (size_t i = begin; i < end; ++i) {
      if (data->cancel != nullptr && data->cancel->Stopped()) return false;
      const double w = std::sqrt(ld.weight[i]);  // the loss's weight multiplies the square
      r[out++] = (y[kAlpha] - log.alpha[i]) * (w / s[0]);
      r[out++] = (y[kBeta] - log.beta[i]) * (w / s[1]);
      if (!log.alpha_dot.empty()) r[out++] = (y[kAlphaDot] - log.alpha_dot[i]) * (w / s[2]);
      if (!log.beta_dot.empty()) r[out++] = (y[kBetaDot] - log.beta_dot[i]) * (w / s[3]);
      if (i + 1 < end || defect) Propagate(&d, v, L, log, i, data->step, &y);
    }
    if (defect) {
      for (int k = 0; k < kFullDim; ++k) {
        r[out++] = (k == kIntegral && !L.integral) ? T(0.0) : (y[k] - p[2][k]) * data->continuity_weight;
      }
    }
    for (int k = 0; k < out; ++k) {
      if (!std::isfinite(Val(r[k]))) return false;
    }
    return true;
  }
};

// Ceres's termination as a fit's: CONVERGENCE, NO_CONVERGENCE (its iteration budget) or failed.
FitTermination TerminationOfSolver(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE: return FitTermination::kConvergence;
    case ceres::NO_CONVERGENCE: return FitTermination::kNoConvergence;
    default: return FitTermination::kFailure;
  }
}

// Dense QR for the usual few dozen unknowns; a long replayed log's hundreds of nodes, each tied
// to its neighbours only, by sparse Cholesky where Ceres has a sparse library.
ceres::Solver::Options SolverOptions(const ceres::Problem& problem, int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  if (problem.NumParameters() > 300) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    }
  }
  o.max_num_iterations = max_iterations;
  o.num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace

ShootingProblem::ShootingProblem() = default;
ShootingProblem::~ShootingProblem() = default;

std::pair<double, double> DomainOf(FitParameter p) {
  switch (p) {
    case FitParameter::kZeta:
    case FitParameter::kRho: return {limits::kMinRatio, limits::kMaxRatio};
    case FitParameter::kNu: return {0.0, limits::kMaxNu};
    case FitParameter::kMotorGain: return {1e-9, 1e3};
    default: return {-limits::kMaxGain, limits::kMaxGain};
  }
}

SolveEnd Solve(const Data& data, std::vector<double>* theta, Shooting* s, int max_iterations,
               ShootingProblem* kept) {
  QuietCeres();
  ceres::Problem::Options po;
  auto problem = std::make_unique<ceres::Problem>(po);
  const Layout& L = data.layout;
  problem->AddParameterBlock(theta->data(), L.theta_size());
  if (L.physical.empty()) problem->SetParameterBlockConstant(theta->data());
  for (size_t i = 0; i < L.physical.size(); ++i) {  // the model's domains (limits.h)
    const auto [lo, hi] = DomainOf(L.physical[i]);
    problem->SetParameterLowerBound(theta->data(), static_cast<int>(i), lo);
    problem->SetParameterUpperBound(theta->data(), static_cast<int>(i), hi);
  }
  for (size_t li = 0; li < data.logs.size(); ++li) {
    const RunLog& log = data.logs[li].log;
    std::vector<Vec<double>>& nodes = s->nodes[li];
    const std::vector<size_t>& starts = s->starts[li];
    for (Vec<double>& node : nodes) {
      problem->AddParameterBlock(node.data(), kFullDim);
      if (!L.integral) {
        problem->SetManifold(node.data(), new ceres::SubsetManifold(kFullDim, {kIntegral}));
      }
    }
    for (size_t k = 0; k < starts.size(); ++k) {
      const bool last = k + 1 == starts.size();
      const size_t end = last ? log.size() : starts[k + 1];
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentCost, kStride>(
          new SegmentCost{&data, li, starts[k], end, !last});
      cost->AddParameterBlock(L.theta_size());
      cost->AddParameterBlock(kFullDim);
      std::vector<double*> blocks{theta->data(), nodes[k].data()};
      if (!last) {
        cost->AddParameterBlock(kFullDim);
        blocks.push_back(nodes[k + 1].data());
      }
      cost->SetNumResiduals(static_cast<int>((end - starts[k]) * SignalCount(log)) +
                            (last ? 0 : kFullDim));
      problem->AddResidualBlock(cost, nullptr, blocks);
    }
  }
  ceres::Solver::Options o = SolverOptions(*problem, max_iterations);
  CancelCallback callback(data.cancel);
  o.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem.get(), &summary);
  kept->problem = std::move(problem);
  if (data.cancel != nullptr) data.cancel->ThrowIfStopped();
  return {static_cast<int>(summary.iterations.size()), TerminationOfSolver(summary.termination_type),
          summary.message};
}

void WeighByLoss(FitLoss kind, const std::vector<std::array<double, 4>>& all, Data* data) {
  std::unique_ptr<ceres::LossFunction> loss;
  if (kind == FitLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(kHuberScale);
  if (kind == FitLoss::kCauchy) loss = std::make_unique<ceres::CauchyLoss>(kCauchyScale);
  if (!loss) return;
  size_t row = 0;
  for (LogData& ld : data->logs) {
    for (size_t i = 0; i < ld.log.size(); ++i, ++row) {
      double worst = 0.0;
      for (int k = 0; k < 4; ++k) {
        if (!std::isnan(all[row][k])) worst = std::max(worst, std::fabs(all[row][k]) / data->sigma[k]);
      }
      double rho[3];
      loss->Evaluate(worst * worst, rho);
      ld.weight[i] = rho[1];
    }
  }
}

std::optional<LinearizedProblem> LinearizeProblem(ShootingProblem* problem, const Data& data,
                                                  std::vector<double>* theta, Shooting* s) {
  const Layout& L = data.layout;
  const int tangent = L.integral ? kFullDim : kFullDim - 1;
  ceres::Problem::EvaluateOptions eo;
  LinearizedProblem l;
  if (!L.physical.empty()) {
    eo.parameter_blocks.push_back(theta->data());
    for (int i = 0; i < L.theta_size(); ++i) l.place.push_back(i);
  }
  // Each column's place in [F, N]; each row a data row (kData), a dropped row of A (kDropped) or
  // the defect of N's column of that index (defect k's state component is node k+1's).
  constexpr long kData = -1, kDropped = -2;
  const long q = static_cast<long>(l.place.size() + s->nodes.size() * static_cast<size_t>(tangent));
  long free_at = static_cast<long>(l.place.size()), later_at = q, defects = 0, data_rows = 0;
  std::vector<long> row_kind;
  for (size_t li = 0; li < s->nodes.size(); ++li) {
    for (size_t j = 0; j < s->nodes[li].size(); ++j) {
      eo.parameter_blocks.push_back(s->nodes[li][j].data());
      for (int k = 0; k < tangent; ++k) l.place.push_back(j == 0 ? free_at++ : later_at++);
    }
    const RunLog& log = data.logs[li].log;
    const std::vector<size_t>& starts = s->starts[li];
    for (size_t k = 0; k < starts.size(); ++k) {
      const bool last = k + 1 == starts.size();
      const size_t end = last ? log.size() : starts[k + 1];
      const size_t rows = (end - starts[k]) * static_cast<size_t>(SignalCount(log));
      row_kind.insert(row_kind.end(), rows, kData);
      data_rows += static_cast<long>(rows);
      for (int c = 0; !last && c < kFullDim; ++c) row_kind.push_back(c == kIntegral && !L.integral ? kDropped : defects++);
    }
  }
  const long later = later_at - q;
  ceres::CRSMatrix crs;
  std::vector<double> residuals;
  if (!problem->problem->Evaluate(eo, &l.cost, &residuals, nullptr, &crs)) return std::nullopt;
  if (static_cast<size_t>(crs.num_rows) != row_kind.size() || static_cast<size_t>(crs.num_cols) != l.place.size() ||
      defects != later) {
    throw std::logic_error("identify: the Jacobian's rows are not the segments' residuals");
  }
  // The four blocks straight from Ceres's compressed rows: only the non-zeros are held.
  std::vector<Eigen::Triplet<double>> df, dn, cf, cn;
  l.r.resize(data_rows);
  l.c.resize(defects);
  for (long row = 0, r = 0; row < crs.num_rows; ++row) {
    const long kind = row_kind[static_cast<size_t>(row)];
    if (kind == kDropped) continue;
    const long at = kind == kData ? r++ : kind;
    (kind == kData ? l.r : l.c)(at) = residuals[static_cast<size_t>(row)];
    for (int k = crs.rows[static_cast<size_t>(row)]; k < crs.rows[static_cast<size_t>(row) + 1]; ++k) {
      const long col = l.place[static_cast<size_t>(crs.cols[static_cast<size_t>(k)])];
      const double v = crs.values[static_cast<size_t>(k)];
      if (v == 0.0) continue;
      auto& target = kind == kData ? (col < q ? df : dn) : (col < q ? cf : cn);
      target.emplace_back(at, col < q ? col : col - q, v);
    }
  }
  const auto build = [](Eigen::SparseMatrix<double>* m, long rows, long cols, const std::vector<Eigen::Triplet<double>>& t) {
    m->resize(rows, cols);
    m->setFromTriplets(t.begin(), t.end());
  };
  build(&l.DF, data_rows, q, df);
  build(&l.DN, data_rows, later, dn);
  build(&l.CF, defects, q, cf);
  build(&l.CN, defects, later, cn);
  return l;
}

}  // namespace identify_detail

namespace detail {

using namespace identify_detail;  // the flow and the shooting problem (flow.h, shooting.h)

Shot ShootLog(const Model& model, const Controller& controller, const RunLog& log,
              const IdentifyOptions& options, const std::vector<double>& theta,
              const std::array<double, 5>& node) {
  Data data;
  data.layout = BuildLayout(model, controller, {log}, options);
  const Layout& L = data.layout;
  if (theta.size() != L.physical.size()) {
    throw std::invalid_argument("ShootLog: theta has one value per fitted parameter");
  }
  data.step = options.step;
  data.logs.push_back({log, std::vector<double>(log.size(), 1.0)});
  data.sigma = {1.0, 1.0, 1.0, 1.0};
  std::vector<double> t = theta;
  t.resize(static_cast<size_t>(L.theta_size()), 0.0);
  std::array<double, 5> y = node;
  ceres::DynamicAutoDiffCostFunction<SegmentCost, kStride> cost(
      new SegmentCost{&data, 0, 0, log.size(), false});
  cost.AddParameterBlock(L.theta_size());
  cost.AddParameterBlock(kFullDim);
  const int n = static_cast<int>(log.size()) * SignalCount(log);
  cost.SetNumResiduals(n);
  std::vector<double> residuals(static_cast<size_t>(n));
  std::vector<double> jt(static_cast<size_t>(n * L.theta_size())), jn(static_cast<size_t>(n * kFullDim));
  const double* parameters[] = {t.data(), y.data()};
  double* jacobians[] = {jt.data(), jn.data()};
  if (!cost.Evaluate(parameters, residuals.data(), jacobians)) {
    throw std::runtime_error("ShootLog: the trajectory left the finite numbers");
  }
  Shot shot;
  shot.residuals = residuals;
  for (int r = 0; r < n; ++r) {
    std::vector<double> row;
    for (size_t k = 0; k < L.physical.size(); ++k) row.push_back(jt[static_cast<size_t>(r * L.theta_size()) + k]);
    for (int k = 0; k < kFullDim; ++k) row.push_back(jn[static_cast<size_t>(r * kFullDim + k)]);
    shot.jacobian.push_back(row);
  }
  return shot;
}

}  // namespace detail
}  // namespace wip
