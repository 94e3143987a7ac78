// The documented domain of every parameter and the bounds on every piece of work (README "Limits").
// Values outside them are refused before any work with wip::invalid_argument naming the field, the
// value and the range; a run whose estimated memory exceeds what the machine has is refused too.
#pragma once

#include <string>

namespace wip::limits {

// zeta = m/M and rho = r/l lie in [kMinRatio, kMaxRatio]; the report at either end takes seconds, not
// the hours the flow's stiffness would cost beyond.
inline constexpr double kMinRatio = 1e-3;
inline constexpr double kMaxRatio = 1e3;
inline constexpr double kMaxGain = 1e4;    // |k1|, |k2|, |k3|, |h0| <= kMaxGain
inline constexpr double kMaxNu = 100.0;    // rolling resistance nu in [0, kMaxNu] (units of M g r)
inline constexpr double kMinTau = 1e-6;    // any run length in tau lies in [kMinTau, kMaxTau]
inline constexpr double kMaxTau = 1e6;
inline constexpr double kMaxAngle = 100.0;  // |alpha|, |alpha'| of initial states and grid ranges
inline constexpr double kMaxWavenumber = 10.0;  // |WAVENUMBER| of bumps:AMP,WAVENUMBER
inline constexpr double kMaxCurvePeriods = 64.0;  // periods of a curve in wip uneven's beta window
inline constexpr long kMaxRows = 10'000'000;    // rows of any table; samples of any trajectory
inline constexpr long kMaxSweepSteps = 1'000'000;
inline constexpr long kMaxAxisPoints = 10'000;  // per axis of a map or a basin grid
inline constexpr long kMaxCells = 10'000'000;   // cells of a map or a basin grid
inline constexpr long kMaxRuns = 100'000;       // noisy runs of a cycle analysis
inline constexpr long kMaxEvaluations = 1'000'000;  // objective evaluations of a tuning phase
inline constexpr long kMaxCycles = 10'000;
// wip identify: the estimated work of a fit (identify/work.cc: all Ceres iterations allowed times
// one evaluation's Runge-Kutta 4 steps on Jets, 17 units each, and its linear algebra, plus the
// covariance's, in units of one RK4 step in doubles, about 1 us), and the values a log may hold
// (rates per s or per tau).
inline constexpr double kMaxIdentifyWork = 1e8;
inline constexpr double kMaxLogTime = 1e9;    // |t| (s) or |tau|
inline constexpr double kMaxLogBeta = 1e9;    // |beta|, rad (as --beta0)
inline constexpr double kMaxLogRate = 1e6;    // |alpha_dot|, |beta_dot|
inline constexpr double kMaxLogTorque = 1e9;  // |torque|, N m or h
inline constexpr long kMaxCurvePoints = 1'000'000;  // level-set points per branch of a separatrix
inline constexpr long kMaxRootCells = 10'000'000;  // cells a root certification examines at most
inline constexpr long kMaxZenoSwitches = 1'000'000;  // switches of the Zeno detector's window
// The digital controller (digital.h): a sample period and a derivative filter's time constant in
// [0, kMaxSamplePeriod] tau, a delay in [0, kMaxDelay] tau and at most kMaxDelaySamples sample
// periods (the commands in flight are states of the loop: its matrix has about that many rows,
// and the scans of the largest period and delay evaluate its eigenvalues hundreds of times).
inline constexpr double kMaxSamplePeriod = 100.0;
// A sample period is 0 (continuous) or at least kMinSamplePeriod: a multiplier e^{lambda T} =
// 1 + lambda T must differ from 1 in doubles (at T = 1e-300 every multiplier is 1.0).
inline constexpr double kMinSamplePeriod = 1e-6;
inline constexpr double kMaxDelay = 100.0;
inline constexpr double kMaxDelaySamples = 256.0;

// Throws wip::invalid_argument(field) unless lo <= value <= hi, with the range in the message.
void RequireCount(const std::string& field, long value, long lo, long hi);

// Throws wip::invalid_argument(field) when `bytes` (an estimate of what the run will hold) exceeds
// half the memory available now, giving the estimate and the available memory in the message.
void RequireMemory(const std::string& field, double bytes);

// An axis of `points` cells (or points) on [lo, hi] that the grid can tell apart: lo < hi, and
// (hi - lo) / points at least kMinAxisStep max(1, |lo|, |hi|); a subnormal or ulp-wide window whose
// cells would coincide is refused. `name` is the axis as the message names it ("alpha", "x axis").
inline constexpr double kMinAxisStep = 1e-12;
void RequireAxis(const std::string& field, const std::string& name, double lo, double hi,
                 long points);

// Run length tau_end in [kMinTau, kMaxTau]; trajectory spacing dt_out either 0 (none) or at least
// tau_end / kMaxRows, so that no run records more than kMaxRows samples.
void RequireRunLength(const std::string& field, double tau_end);
void RequireOutputSpacing(const std::string& field, double dt_out, double tau_end);

// Bytes held per row of a recorded trajectory or table: the sample, its CSV line and the growth of
// the vectors that hold them (an estimate, on the high side).
inline constexpr double kBytesPerRow = 400.0;

// Bytes available now: MemAvailable of /proc/meminfo (else the physical memory), and no more than a
// cgroup v2 memory.max allows beyond its memory.current.
double AvailableMemory();

}  // namespace wip::limits
