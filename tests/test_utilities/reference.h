// Reference values computed independently of the toolkit (sympy, mpmath at 30 digits, scipy
// DOP853/Radau at rtol <= 1e-12), copied from the project's shared reference files. Each constant
// names the file and the field it came from.
#pragma once

namespace wip::reference {

// golden_smooth.json: meta.parameters
inline constexpr double kZeta = 10.0;
inline constexpr double kRho = 0.2;

// golden_smooth.json: uncontrolled.horizontal.eigenvalues (+-sqrt((zeta+2)/2))
inline constexpr double kUncontrolledSaddleEigenvalue = 2.449489742783178;
// golden_smooth.json: uncontrolled.inclined_eps_0p2 (eps = 0.2)
inline constexpr double kInclineEps = 0.2;
inline constexpr double kPaperPrintedAlphaS = 0.016171160883978814;  // paper_printed_formula_alpha_s
inline constexpr double kPaperAlphaS = -0.016171160883978814;        // P_alpha_s
inline constexpr double kPaperBetaDdotS = -0.0827788878312755;       // P_betaddot_s
inline constexpr double kPaperEigenvalueS = 2.212374759841552;       // P_eigenvalues_at_alpha_s
inline constexpr double kPhysicalAlphaS = -0.18310910356194726;      // A_alpha_s
inline constexpr double kPhysicalBetaDdotS = -0.9105677661440306;    // A_betaddot_s
inline constexpr double kPhysicalEigenvalueS = 2.4233987502203522;   // A_eigenvalues_at_alpha_s

// golden_smooth.json: horizontal_PD.{P,A,B}.k1_threshold
inline constexpr double kPaperK1Threshold = 1.1450381679389312;
inline constexpr double kPhysicalK1Threshold = 4.838709677419355;
inline constexpr double kPhysicalLK1Threshold = 0.967741935483871;

// golden_smooth.json: PID_linearised.{P,A,B}.s
inline constexpr double kPaperS = 5.24;
inline constexpr double kPhysicalS = 1.24;
inline constexpr double kPhysicalLS = 6.2;

// trajectories.json: cases[0] "sim-paper-flat" (paper preset, flat, k1 = 1.5, k2 = 0.05,
// alpha0 = 0.5, tau = 20), scipy DOP853 at rtol 1e-13, cross-checked with Radau to 1.03e-13.
struct TrajectoryFinal {
  double alpha, alpha_dot, beta, beta_dot, A;
};
inline constexpr TrajectoryFinal kSimPaperFlat{0.04019972361511474, 0.015481869246936023,
                                               26.336671196938482, 0.9408058237229617,
                                               0.17616851530416916};

// tests/data/reference/exact_basin_area.json: cases[i].area, the exact basin's area (stable
// manifolds closed with the window, Green's theorem) from an independent scipy DOP853 integration at
// rtol 1e-12 / atol 1e-14 with the Green integral as a state; spread against rtol 1e-13 and a
// tenfold smaller offset <= 4.6e-12. Made by
//   /usr/bin/python3 tests/data/reference/exact_basin_area.py > tests/data/reference/exact_basin_area.json
// Paper preset, zeta 10, rho 0.2, window |alpha|, |alpha'| <= 1.5 unless said.
inline constexpr double kExactAreaW1 = 2.1056710773282474;  // "W1": flat, k1 1.5, k2 0.05
inline constexpr double kExactAreaK1_2p5K2_0p3 = 6.874769026556745;  // flat, k1 2.5, k2 0.3
inline constexpr double kExactAreaIncline0p2 = 1.4340040831305048;   // eps 0.2, k1 1.5, k2 0.05
// physical-l, flat, k1 1.5, k2 0.1, window alpha in [-1.2, 1.4], alpha' in [-2, 1]
inline constexpr double kExactAreaPhysicalLAsym = 4.400070170676637;

}  // namespace wip::reference
