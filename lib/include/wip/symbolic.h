// The symbolic layer: the equations of motion derived from the paper's Lagrangian (section 2), the
// library's own right-hand sides and conservation laws proved equal to them, and the paper's
// printed equations checked one by one. Computer algebra is GiNaC, behind lib/src/symbolic/ only:
// this header speaks in strings (GiNaC syntax for input, GiNaC and LaTeX text for output). Output
// is canonical: the operands of sums and products are printed in an order of their own, so the
// same expression gives the same text and LaTeX in every process.
//
// Derivation (units M, l, sqrt(l/g); ERRATA.md section 2): x = u + sin a, y = v + cos a,
// u' = rho beta' cos z, v' = -sigma rho beta' sin z (sigma = -1 is the stated S-convention, +1 the
// cos(alpha - z) look the paper prints), T = (zeta/2)(x'^2 + y'^2) + (1/2)(rho^2 beta'^2 + u'^2 + v'^2),
// Pi = zeta cos a + gamma Y(beta) with Y' = rho sin z, generalised forces Q_alpha = -zeta c_a h and
// Q_beta = rho (c_b h + phi). The preset supplies (sigma, gamma, c_a, c_b); the Lagrangian is the
// section-2 one exactly when gamma = -sigma (1 + zeta), i.e. when the potential's path is the
// kinetic energy's path and carries both masses.
//
// GiNaC is not thread-safe: call these functions from one thread at a time.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/model.h"

namespace wip {

// A derivation covers each ground of model.h's SurfaceKind: flat (z = 0), incline (z = eps), soft
// (flat with the rolling resistance phi on the wheel, a slip branch phi = -nu sgn), curve
// (z = z(beta)).

struct DerivedEquation {
  std::string name;        // e.g. "alpha_ddot"
  std::string expression;  // GiNaC text
  std::string latex;
};

struct SymbolicCheck {
  std::string name;
  std::string name_latex;            // the same, LaTeX (text mode, mathematics in $...$)
  bool passed = false;
  std::string difference;            // the simplified symbolic difference: "0" when proved
  std::string difference_latex;      // the same, LaTeX (math mode)
  double numeric_difference = 0.0;   // largest |difference| at the random states (0 if none)
  int states = 0;                    // random states evaluated
};

enum class Verdict {
  kAgrees,        // equal to the derivation (after simplification)
  kTypo,          // one sign, factor 2 or bracket away from the derivation (for a law: one such
                  // correction makes it conserved, e.g. ERRATA row 32)
  kWrong,         // differs from the derivation in more than a typo
  kInconsistent,  // contradicts another printed equation it claims to follow from
  kNotConserved,  // a conservation law whose derivative along the flow is not its stated rate,
                  // and that no single-term correction makes conserved
};
inline constexpr EnumName<Verdict> kVerdictNames[] = {
    {Verdict::kAgrees, "agrees"},
    {Verdict::kTypo, "typo"},
    {Verdict::kWrong, "wrong"},
    {Verdict::kInconsistent, "inconsistent"},
    {Verdict::kNotConserved, "not_conserved"},
};
std::string_view ToString(Verdict verdict);

// The system a printed equation is checked in: the paper's own model (preset paper) or the
// section-2 Lagrangian with mu = 2Mrgh (physics); the other one is checked too.
enum class PaperReference { kPaper, kPhysics };
inline constexpr EnumName<PaperReference> kPaperReferenceNames[] = {
    {PaperReference::kPaper, "paper"},
    {PaperReference::kPhysics, "physics"},
};
std::string_view ToString(PaperReference reference);

// One printed equation of the paper, checked.
struct PaperVerdict {
  std::string label;            // the paper's \label where it has one, else what the display is
  std::string part;             // which row or term of the display ("alpha row"), may be empty
  std::string label_latex;      // LaTeX (text mode) of a label or part with mathematics in it;
  std::string part_latex;       // empty where the plain text is the name
  std::string section;          // the paper's section
  std::string errata;           // the ERRATA.md / SOFT.md row it covers
  PaperReference reference = PaperReference::kPaper;
  Verdict verdict = Verdict::kWrong;
  bool agrees_with_paper_model = false;  // holds in the paper's own system (preset paper)
  bool agrees_with_physics = false;      // holds in the section-2 Lagrangian with mu = 2Mrgh
  std::string difference;       // derived minus printed, simplified ("0" when it agrees)
  std::string difference_latex; // the same, LaTeX (math mode)
  double numeric_difference = 0.0;  // |difference| at the paper's parameters (quantities)
  std::string fix;              // what makes it agree, or what it contradicts
  std::string fix_latex;        // the same, LaTeX (text mode, its expressions in math mode)
  std::string printed;          // as entered (GiNaC text)
  std::string printed_latex;
  std::string derived_latex;    // the derived form it is compared with
  std::string name() const;     // "label (part)", or the label alone
};

struct DeriveOptions {
  Preset preset = Preset::kPaper;
  SurfaceKind surface = SurfaceKind::kFlat;
  int random_states = 1000;  // per right-hand side; [0, 1e6]
  std::uint64_t seed = 1;
  bool check_paper = false;
};

struct Derivation {
  Preset preset = Preset::kPaper;
  SurfaceKind surface = SurfaceKind::kFlat;
  std::vector<DerivedEquation> equations;
  std::vector<SymbolicCheck> checks;      // the library proved against the derivation
  std::vector<SymbolicCheck> properties;  // facts of the preset's model (hold or not, no defect)
  std::vector<PaperVerdict> paper;        // filled when check_paper
  bool all_passed() const;
};

// Derives the equations of the preset on the surface, proves the library's right-hand sides,
// conservation laws and PID polynomial against them, and (check_paper) checks the paper.
Derivation Derive(const DeriveOptions& options);

// The paper's printed equations (lib/data/paper_equations.toml, compiled in), checked. A different
// data file may be passed as TOML text; a malformed one throws invalid_argument naming the entry.
std::vector<PaperVerdict> CheckPaper();
std::vector<PaperVerdict> CheckPaper(std::string_view toml_text, std::string_view source);
std::string_view PaperEquationsData();

// Derived minus expected, simplified; "0" when they are equal. `quantity` is alpha_ddot or
// beta_ddot of the preset's full system on the surface, with the torque h left symbolic. The
// expected form is GiNaC text in the symbols alpha, alpha_dot, beta_dot, eps, z, z1 (= z'), zeta,
// rho, h, nu, sgn (the slip branch, phi = -nu sgn). Tests compare it with ERRATA.md 2.2-2.4.
std::string DerivedDifference(Preset preset, SurfaceKind surface, std::string_view quantity,
                              std::string_view expected);

// dE/dtau of `law` along the derived reduced flow with h = h0 + k1 alpha + k2 alpha', minus `rate`,
// simplified; "0" when the law has that rate. Tests check ERRATA.md 2.4 with it.
std::string ConservationLawDifference(Preset preset, SurfaceKind surface,
                                      std::string_view law, std::string_view rate);

// The holding friction f of the stick mode (SOFT.md section 1: the friction torque the ground must
// supply, phi = -f, to keep beta' = beta'' = 0), derived from the Lagrange equations of the preset
// on flat or soft ground (a path z = 0; another surface throws invalid_argument), minus `friction`,
// simplified; "0" when equal. `friction` is GiNaC text in alpha, alpha_dot, zeta, rho and the
// torque h. Tests check SOFT.md's f with it; `wip derive` proves dynamics.h StickFriction so.
std::string HoldingFrictionDifference(Preset preset, SurfaceKind surface,
                                      std::string_view friction);

// df/dtau of that f along the derived stick flow (the held body's alpha'', beta' = 0, A' = alpha)
// under h = h0 + k1 alpha + k2 alpha' + k3 A, minus `rate` (GiNaC text in alpha, alpha_dot, A,
// zeta, rho, h0, k1, k2, k3), simplified; "0" when equal.
std::string StickFrictionRateDifference(Preset preset, SurfaceKind surface,
                                        std::string_view rate);

// Simplified a - b for two expressions in the symbols above ("0" when equal): trigonometric
// functions of sums and multiples are expanded and sin^2 + cos^2 = 1 applied.
std::string SimplifiedDifference(std::string_view a, std::string_view b);

}  // namespace wip
