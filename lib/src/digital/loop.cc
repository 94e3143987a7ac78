// The one-period map of the sampled, delayed loop (digital.h): the exact zero-order-hold
// discretisation of the linearised plant, split at the instant the delayed command lands, with the
// integral, the filter, the previous sample and the commands in flight as states. The only file
// that includes Eigen's MatrixFunctions (the matrix exponential).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <fmt/format.h>

#include "digital/digital_internal.h"
#include "wip/digital.h"
#include "wip/error.h"
#include "wip/limits.h"

namespace wip {
namespace {

// x(t) = Phi(t) x(0) + Gamma(t) u for a held u: the exponential of [[Ac, Bc], [0, 0]] t.
struct Hold {
  Eigen::Matrix2d phi;
  Eigen::Vector2d gamma;
};
Hold HoldOver(const LinearPlant& p, double t) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = p.a21;
  m(1, 1) = p.a22;
  m(1, 2) = p.b;
  const Eigen::Matrix3d e = (m * t).exp();
  return {e.topLeftCorner<2, 2>(), e.block<2, 1>(0, 2)};
}

// The integral of e^{Ac s} over [0, t], T phi_1(Ac t): the upper-right block of the exponential of
// [[Ac, I], [0, 0]] t. Phi(t) - I = Ac times it, without the cancellation of subtracting I.
Eigen::Matrix2d HoldIntegral(const LinearPlant& p, double t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = p.a21;
  m(1, 1) = p.a22;
  m(0, 2) = 1.0;
  m(1, 3) = 1.0;
  return (m * t).exp().topRightCorner<2, 2>();
}

// The one-period map M = I + T Delta: Delta built without cancellation, so that a multiplier
// mu = 1 + T nu within rounding of 1 keeps its distance from the circle (nu = eig(Delta)).
struct Map {
  Eigen::MatrixXd M, delta;
};

// The map on every state, A included, and the states' names.
Map FullMap(const LinearPlant& plant, const Gains& g, const DigitalController& d,
                        std::vector<std::string>* names) {
  const double T = d.sample_period;
  const double r = d.delay_fraction ? *d.delay_fraction : d.Delay() / T;  // D / T
  const int m = static_cast<int>(std::floor(r));
  const double delta = (r - m) * T;  // D = m T + delta, 0 <= delta < T
  const int L = m + (delta > 0.0 ? 1 : 0);  // commands in flight: u_{k-1} ... u_{k-L}
  const bool derivative = g.k2 != 0.0;
  const bool filter = derivative && d.derivative_filter > 0.0;
  const bool previous = derivative && d.derivative == DerivativeSource::kDifference;
  *names = {"alpha", "alpha_dot", "A"};
  const int iA = 2;
  int next = 3;
  const int iF = filter ? next++ : -1;
  const int iP = previous ? next++ : -1;
  const int iS = next;
  const int n = iS + L;
  if (filter) names->push_back("filter");
  if (previous) names->push_back("alpha_previous");
  for (int i = 1; i <= L; ++i) names->push_back(fmt::format("u[k-{}]", i));

  // The derivative estimate D_k and the command u_k as rows on the state z_k.
  Eigen::RowVectorXd raw = Eigen::RowVectorXd::Zero(n);
  if (previous) {
    raw(0) = 1.0 / T;
    raw(iP) = -1.0 / T;
  } else {
    raw(1) = 1.0;
  }
  Eigen::RowVectorXd estimate = raw;
  if (filter) {  // backward Euler: D_k = (TF D_{k-1} + T d_k) / (TF + T)
    const double tf = d.derivative_filter;
    estimate = (T / (tf + T)) * raw;
    estimate(iF) += tf / (tf + T);
  }
  Eigen::RowVectorXd command = Eigen::RowVectorXd::Zero(n);
  command(0) = g.k1;
  command(iA) = g.k3;
  if (derivative) command += g.k2 * estimate;
  const auto in_flight = [&](int j) -> Eigen::RowVectorXd {  // u_{k-j}
    if (j == 0) return command;
    return Eigen::RowVectorXd::Unit(n, iS + j - 1);
  };

  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  const Hold late = HoldOver(plant, T - delta);  // u_{k-m} on [t_k + delta, t_{k+1})
  M.topRows<2>() += late.gamma * in_flight(m);
  if (delta > 0.0) {  // u_{k-m-1} on [t_k, t_k + delta), carried to t_{k+1}
    const Eigen::Vector2d early = late.phi * HoldOver(plant, delta).gamma;
    M.topRows<2>() += early * in_flight(m + 1);
  }
  // The plant's own part, Phi(T) = I + Ac W: Delta's top rows are (Ac W + the inputs' part) / T.
  Eigen::Matrix2d ac;
  ac << 0.0, 1.0, plant.a21, plant.a22;
  const Eigen::Matrix2d phi_minus_identity = ac * HoldIntegral(plant, T);
  Eigen::MatrixXd top_delta = M.topRows<2>() / T;
  top_delta.leftCols<2>() += phi_minus_identity / T;
  M.topLeftCorner<2, 2>() += HoldOver(plant, T).phi;
  M(iA, iA) = 1.0;  // A_{k+1} = A_k + T alpha_k
  M(iA, 0) = T;
  if (filter) M.row(iF) = estimate;
  if (previous) M(iP, 0) = 1.0;
  if (L > 0) {
    M.row(iS) = command;
    for (int i = 1; i < L; ++i) M(iS + i, iS + i - 1) = 1.0;
  }
  // The other rows are exact (the integral, the filter, the shift register): (M - I) / T, with
  // the filter's diagonal tf / (tf + T) - 1 = -T / (tf + T) written out.
  Eigen::MatrixXd delta_map = (M - Eigen::MatrixXd::Identity(n, n)) / T;
  delta_map.topRows<2>() = top_delta;
  if (filter) delta_map(iF, iF) = -1.0 / (d.derivative_filter + T);
  return {M, delta_map};
}

// The deciding states: all but A under PD, whose column is the unit vector (it feeds nothing back).
Eigen::MatrixXd WithoutState(const Eigen::MatrixXd& full, int skip) {
  const int n = static_cast<int>(full.rows());
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    if (i != skip) keep.push_back(i);
  }
  Eigen::MatrixXd M(n - 1, n - 1);
  for (int r = 0; r < n - 1; ++r) {
    for (int c = 0; c < n - 1; ++c) M(r, c) = full(keep[r], keep[c]);
  }
  return M;
}
Map DecidingMap(const LinearPlant& plant, const Gains& g, const DigitalController& d,
                std::vector<std::string>* names, bool* excluded_A) {
  const Map full = FullMap(plant, g, d, names);
  *excluded_A = g.k3 == 0.0;
  if (!*excluded_A) return full;
  names->erase(names->begin() + 2);
  return {WithoutState(full.M, 2), WithoutState(full.delta, 2)};
}

// mu = 1 + T nu (nu = eig(Delta)) with |mu| - 1 = T (2 Re nu + T |nu|^2) / (|mu| + 1), free of
// the cancellation of |mu| - 1; largest first.
std::vector<detail::Multiplier> SortedMultipliers(const Eigen::MatrixXd& delta, double T) {
  std::vector<detail::Multiplier> out;
  if (delta.rows() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(delta, false);
  for (int i = 0; i < delta.rows(); ++i) {
    const std::complex<double> nu = es.eigenvalues()[i];
    const std::complex<double> mu = 1.0 + T * nu;
    out.push_back({mu, T * (2.0 * nu.real() + T * std::norm(nu)) / (std::abs(mu) + 1.0)});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.excess != b.excess ? a.excess > b.excess : a.mu.imag() > b.mu.imag();
  });
  return out;
}
std::vector<std::complex<double>> Values(const std::vector<detail::Multiplier>& m) {
  std::vector<std::complex<double>> mu;
  for (const auto& x : m) mu.push_back(x.mu);
  return mu;
}

// det(z I - M) from M's Hessenberg form by the recurrence on its leading blocks, highest first.
std::vector<double> CharacteristicPolynomial(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  if (n == 0) return {1.0};
  const Eigen::MatrixXd H = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(A).matrixH();
  std::vector<std::vector<double>> p(n + 1);  // lowest degree first
  p[0] = {1.0};
  for (int k = 1; k <= n; ++k) {
    std::vector<double> pk(k + 1, 0.0);
    for (int j = 0; j < k; ++j) {
      pk[j + 1] += p[k - 1][j];
      pk[j] -= H(k - 1, k - 1) * p[k - 1][j];
    }
    double product = 1.0;
    for (int i = k - 1; i >= 1; --i) {
      product *= H(i, i - 1);
      const double w = H(i - 1, k - 1) * product;
      for (size_t j = 0; j < p[i - 1].size(); ++j) pk[j] -= w * p[i - 1][j];
    }
    p[k] = std::move(pk);
  }
  return std::vector<double>(p[n].rbegin(), p[n].rend());
}

void RequireSampled(const DigitalController& d) {
  if (!(d.sample_period > 0.0)) {
    throw invalid_argument("sample_period", fmt::format(
        "sample_period = {:g} is continuous: the one-period map needs a period, allowed (0, {:g}]",
        d.sample_period, limits::kMaxSamplePeriod));
  }
}

}  // namespace

std::vector<detail::Multiplier> detail::MultipliersUnchecked(const LinearPlant& plant,
                                                            const Gains& gains,
                                                            const DigitalController& digital) {
  std::vector<std::string> names;
  bool excluded = false;
  return SortedMultipliers(DecidingMap(plant, gains, digital, &names, &excluded).delta,
                           digital.sample_period);
}

double detail::RadiusExcessUnchecked(const LinearPlant& plant, const Gains& gains,
                                     const DigitalController& digital) {
  const auto mu = MultipliersUnchecked(plant, gains, digital);
  return mu.empty() ? -1.0 : mu.front().excess;
}

DigitalLoop DiscretiseLoop(const LinearPlant& plant, const Gains& gains,
                           const DigitalController& digital) {
  digital.ValidateWith(gains);
  RequireSampled(digital);
  DigitalLoop loop;
  bool excluded_A = false;
  const Map map = DecidingMap(plant, gains, digital, &loop.states, &excluded_A);
  const Eigen::MatrixXd& M = map.M;
  if (excluded_A) {
    loop.excluded_states = {"A"};
    loop.excluded_multipliers = {1.0};
  }
  loop.matrix.assign(M.rows(), std::vector<double>(M.cols()));
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = 0; c < M.cols(); ++c) loop.matrix[r][c] = M(r, c);
  }
  const auto mu = SortedMultipliers(map.delta, digital.sample_period);
  loop.multipliers = Values(mu);
  loop.spectral_radius = mu.empty() ? 0.0 : std::abs(mu.front().mu);
  loop.radius_excess = mu.empty() ? -1.0 : mu.front().excess;
  loop.characteristic_polynomial = CharacteristicPolynomial(M);
  return loop;
}

detail::SampledPlant detail::SamplePlant(const LinearPlant& plant,
                                         const DigitalController& d) {
  const double T = d.sample_period;
  const double r = d.delay_fraction ? *d.delay_fraction : d.Delay() / T;  // as FullMap
  SampledPlant s;
  s.m = static_cast<int>(std::floor(r));
  s.delta = (r - s.m) * T;
  const Hold late = HoldOver(plant, T - s.delta), whole = HoldOver(plant, T);
  const Eigen::Vector2d early =
      s.delta > 0.0 ? Eigen::Vector2d(late.phi * HoldOver(plant, s.delta).gamma)
                    : Eigen::Vector2d::Zero();
  Eigen::Matrix2d ac;
  ac << 0.0, 1.0, plant.a21, plant.a22;
  const Eigen::Matrix2d rate = ac * HoldIntegral(plant, T) / T;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      s.phi[i][j] = whole.phi(i, j);
      s.rate[i][j] = rate(i, j);
    }
    s.late[i] = late.gamma(i);
    s.early[i] = early(i);
  }
  return s;
}

double SpectralRadius(const LinearPlant& plant, const Gains& gains,
                      const DigitalController& digital) {
  digital.ValidateWith(gains);
  RequireSampled(digital);
  const auto mu = detail::MultipliersUnchecked(plant, gains, digital);
  return mu.empty() ? 0.0 : std::abs(mu.front().mu);
}

}  // namespace wip
