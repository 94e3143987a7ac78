#include "wip/report.h"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "wip/claims.h"
#include "wip/cleanup.h"
#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/invariants.h"
#include "wip/io.h"
#include "wip/linearize.h"
#include "wip/parallel.h"
#include "wip/routh_hurwitz.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/soft.h"
#include "wip/stability_map.h"
#include "wip/tuning.h"

#ifndef WIP_VERSION
#define WIP_VERSION "0.0.0"
#endif

namespace wip {

const char* LibraryVersion() { return WIP_VERSION; }

bool TexAvailable() { return std::system("command -v pdflatex >/dev/null 2>&1") == 0; }

namespace {
// Runs `/bin/sh -c command` and returns its exit status (-1: not started or killed).
int RunShell(const std::string& command) {
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = -1;
  if (::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    return -1;
  }
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}
}  // namespace

int RunPdflatex(const std::filesystem::path& dir, const std::string& job) {
  // FORCE_SOURCE_DATE=1: under SOURCE_DATE_EPOCH the PDF's dates are that time (reproducible).
  const std::string pass = fmt::format("FORCE_SOURCE_DATE=1 pdflatex -interaction=nonstopmode "
                                       "-halt-on-error {}.tex >>latex.log 2>&1", job);
  // Two passes, then more while LaTeX asks for a rerun (references, longtable widths), four at most.
  const std::string rerun = fmt::format("{{ ! grep -Eq 'Rerun to get|Rerun LaTeX' {}.log || {}; }}",
                                        job, pass);
  const std::string cmd = fmt::format("cd '{}' && : >latex.log && {} && {} && {} && {}", dir.string(),
                                      pass, pass, rerun, rerun);
  // Not std::system: it ignores SIGINT in the caller, so Ctrl-C would not reach the cleanup.
  return RunShell(cmd);
}

LatexLog ReadLatexLog(const std::filesystem::path& log) {
  LatexLog result;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Overfull \\hbox", 0) == 0) ++result.overfull_boxes;
    if (line.find("LaTeX Warning: Reference") != std::string::npos ||
        line.find("LaTeX Warning: Citation") != std::string::npos ||
        line.find("There were undefined references") != std::string::npos) {
      ++result.undefined_references;
    }
  }
  return result;
}

namespace {

namespace fs = std::filesystem;

std::string N(double v, int digits = 10) {
  if (std::isnan(v)) return "--";
  if (std::isinf(v)) return v > 0 ? "$\\infty$" : "$-\\infty$";
  std::string s = fmt::format("{:.{}g}", v, digits);
  const auto e = s.find('e');
  if (e != std::string::npos) {
    const int exponent = std::stoi(s.substr(e + 1));
    s = fmt::format("{}\\cdot 10^{{{}}}", s.substr(0, e), exponent);
  }
  return "$" + s + "$";
}

// The same number for use inside math mode (no dollars).
std::string M(double v, int digits = 10) {
  std::string s = N(v, digits);
  if (s.size() >= 2 && s.front() == '$' && s.back() == '$') s = s.substr(1, s.size() - 2);
  return s;
}

std::string Complex(const std::complex<double>& z) {
  if (std::fabs(z.imag()) < 1e-14) return N(z.real(), 8);
  return fmt::format("${:.8g} {} {:.8g}i$", z.real(), z.imag() < 0 ? "-" : "+", std::fabs(z.imag()));
}

std::string PresetTex(Preset p) {
  switch (p) {
    case Preset::kPaper: return "\\texttt{paper}";
    case Preset::kPhysical: return "\\texttt{physical}";
    case Preset::kPhysicalL: return "\\texttt{physical-l}";
  }
  return "?";
}


// Text for LaTeX, with a break allowed inside the paper's long camel-case \label names.
std::string Breakable(const std::string& label) {
  std::string out;
  for (size_t i = 0; i < label.size(); ++i) {
    if (i > 0 && std::isupper(static_cast<unsigned char>(label[i])) &&
        std::islower(static_cast<unsigned char>(label[i - 1]))) {
      out += "\\allowbreak{}";
    }
    out += TexText(std::string(1, label[i]));
  }
  return out;
}

// A formula that may be wider than the line, broken rather than shrunk: the canonical printer
// sets no \left..\right, so TeX may break it after any + or -; continued lines are indented.
std::string BrokenMath(const std::string& lead, const std::string& latex, bool display) {
  return "{\\raggedright\\hangindent=2em\\hangafter=1\\noindent " + lead + "$" +
         (display ? "\\displaystyle " : "") + latex + "$\\par}";
}

// The preamble lines both documents share: T1 text (so <, >, | print as themselves) and, under
// SOURCE_DATE_EPOCH with FORCE_SOURCE_DATE=1, a PDF without a time-dependent trailer /ID.
std::string CommonPreamble() {
  return "\\usepackage[T1]{fontenc}\n\\IfFileExists{lmodern.sty}{\\usepackage{lmodern}}{}\n"
         "\\ifdefined\\pdftrailerid\\pdftrailerid{}\\fi\n";
}

class Builder {
 public:
  Builder(const Study& study, const ReportOptions& o, const ProgressCallback& p)
      : st_(study), o_(o), progress_(p), params_(study.params()) {}

  ReportSummary Run() {
    const std::vector<std::function<void()>> sections = {
        [&] { SectionModel(); },    [&] { SectionFlat(); },     [&] { SectionIncline(); }, [&] { SectionPid(); },
        [&] { SectionSoft(); },     [&] { SectionPhysical(); }, [&] { SectionTuning(); },  [&] { SectionErrata(); },
        [&] { SectionClaims(); }};
    for (size_t i = 0; i < sections.size(); ++i) {
      sections[i]();
      if (progress_) progress_(i + 1, sections.size() + 1);
    }
    WriteKeyNumbers();
    WriteTex();
    if (o_.pdf) BuildPdf();
    if (progress_) progress_(sections.size() + 1, sections.size() + 1);
    return summary_;
  }

 private:
  std::string Provenance(const std::string& what) const {
    return fmt::format("wip {} report: study {}; zeta {:g}, rho {:g}; {}", LibraryVersion(),
                       fs::path(st_.source).filename().string(), params_.zeta(), params_.rho(), what);
  }
  void Csv(const std::string& name, const CsvTable& t) {
    t.Write((fs::path(o_.out_dir) / name).string());
    summary_.files.push_back(name);
  }
  void Key(const std::string& name, double v) { summary_.key_numbers.push_back({name, v}); }
  wip::Model MakeModel(Preset p, Surface s = wip::Flat{}) const { return wip::Model(params_, p, std::move(s)); }
  static Controller Pd(double k1, double k2, double k3 = 0.0, double h0 = 0.0) {
    Controller c;
    c.gains = {k1, k2, k3, h0};
    return c;
  }
  Preset Main() const { return st_.presets.front(); }

  // ---- section 2: the model ----
  void SectionModel() {
    tex_ += R"(\section{The model}
\begin{figure}[H]\centering
\begin{tikzpicture}[thick,scale=0.8]
\draw (-1.5,0)--(2,0); \foreach \x in {-1.5,-1.2,...,1.8} \draw (\x,-0.3)--(\x+0.3,0);
\draw (0,1) circle [radius=1]; \fill (0,1) circle [radius=0.08];
\draw (0,1)--(1,4); \draw[fill=white] (1,4) circle [radius=0.35];
\draw[thin,dashed] (0,1)--(0,4.5); \draw[thin,->] (0,3) arc[start angle=90,end angle=72,radius=2]; \node at (0.35,3.25) {$\alpha$};
\draw[thin,->] (1.3,1) arc[start angle=0,end angle=60,radius=1.3]; \node at (1.5,1.9) {$\beta$};
\node at (1.55,4.2) {$m$}; \node at (-1.2,1.6) {$M, r$}; \node at (0.75,2.4) {$l$};
\end{tikzpicture}
\caption{The wheeled inverted pendulum: a point mass $m$ on a massless rod of length $l$ on a wheel rim of mass $M$ and radius $r$; $\alpha$ is the tilt, $\beta$ the wheel angle, both positive towards $+x$. $\zeta=m/M$, $\rho=r/l$, $\tau=\sqrt{g/l}\,t$.}
\end{figure}
The toolkit implements the generic form of the corrected equations (ERRATA \S2.2--2.3):
\[ a(\alpha)\ddot\alpha = (\zeta+2)\sin\alpha + \gamma\sin\varepsilon\cos\theta - \tfrac{\zeta}{2}\dot\alpha^2\sin2\theta - 2f(\alpha)h,\quad
\theta=\alpha-\sigma\varepsilon,\ a=2+\zeta\sin^2\theta,\ f=p\cos\theta+q, \]
with $h=h_0+k_1\alpha+k_2\dot\alpha+k_3\int\alpha$, and the full two-degree-of-freedom system on a path of slope $z(\beta)$ with torque coefficients $c_a$ (in the $\alpha$-equation) and $c_b$ (in the $\beta$-equation). The three presets:
)";
    CsvTable t({"preset", "sigma", "gamma", "c_a", "c_b", "p", "q", "k1_threshold"},
               {Provenance("preset coefficients (ERRATA.md 2.3)")});
    tex_ += "\\begin{table}[H]\\centering\\begin{tabular}{lrrrrrrr}\\toprule\n"
            "preset & $\\sigma$ & $\\gamma$ & $c_a$ & $c_b$ & $p$ & $q$ & $k_1^*$\\\\\\midrule\n";
    for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
      const wip::Model m = MakeModel(p);
      const Coefficients& k = m.coefficients();
      t.AddTextRow({std::string(ToString(p)), FormatNumber(k.sigma), FormatNumber(k.gamma),
                    FormatNumber(k.c_a), FormatNumber(k.c_b), FormatNumber(k.p), FormatNumber(k.q),
                    FormatNumber(K1Threshold(m))});
      tex_ += fmt::format("{} & {} & {} & {} & {} & {} & {} & {}\\\\\n", PresetTex(p), N(k.sigma),
                          N(k.gamma), N(k.c_a), N(k.c_b), N(k.p), N(k.q), N(K1Threshold(m)));
      Key(fmt::format("k1_threshold_{}", ToString(p)), K1Threshold(m));
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{Presets (\\texttt{presets.csv}). \\texttt{paper} is "
            "the paper's own system with its typos fixed: it reproduces the paper's numbers but its "
            "torques are not an action-reaction pair. \\texttt{physical}: $\\mu=2Mr\\,g\\,h$; "
            "\\texttt{physical-l}: $\\mu=2Ml\\,g\\,h$.}\\end{table}\n";
    Csv("presets.csv", t);
  }

  // ---- section 4: flat ground ----
  void SectionFlat() {
    const Preset p = Main();
    const wip::Model m = MakeModel(p);
    const double k1 = st_.k1 * GainScale(p, params_.rho()), k2 = st_.k2 * GainScale(p, params_.rho());
    const Controller c = Pd(k1, k2);
    const SeparatrixSummary sep = TraceSeparatrix(m, c.gains);
    CsvTable curve({"alpha", "alpha_dot"}, {Provenance(fmt::format("flat separatrix, preset {}, k1 {:g} (k2 = 0 flow)", ToString(p), k1))});
    for (const auto& q : sep.curve) curve.AddRow({q[0], q[1]});
    Csv("flat-separatrix.csv", curve);
    CsvTable traj({"tau", "alpha", "alpha_dot"}, {Provenance(fmt::format("flat trajectories, preset {}, k1 {:g}, k2 {:g}, alpha'(0) = 0, rk78 rtol 1e-10", ToString(p), k1, k2))});
    for (double a0 : st_.portrait_tilts) {
      for (double sign : {1.0, -1.0}) {
        SimulateOptions so;
        so.method = Method::kRk78;
        so.rtol = 1e-10;
        so.atol = 1e-12;
        so.equations = Equations::kReduced;
        so.tau_end = 40.0;
        so.dt_out = 0.1;  // pgfplots keeps every point in TeX's memory: a few thousand per plot
        so.fall_angle = 1.6;
        State s0;
        s0.alpha = sign * a0;
        for (const Sample& q : Simulate(m, c, s0, so).trajectory) {
          traj.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
        }
        traj.AddRow({NAN, NAN, NAN});
      }
    }
    Csv("flat-trajectories.csv", traj);
    tex_ += fmt::format(R"(\section{{Flat ground (paper, section 4)}}
\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[width=0.8\textwidth,height=0.5\textwidth,xlabel=$\alpha$,ylabel=$\dot\alpha$,xmin=-1.6,xmax=1.6,ymin=-1.6,ymax=1.6,unbounded coords=jump]
\addplot[gray,thin] table[x=alpha,y=alpha_dot,col sep=comma,comment chars={{\#}}] {{flat-trajectories.csv}};
\addplot[red,thick] table[x=alpha,y=alpha_dot,col sep=comma,comment chars={{\#}}] {{flat-separatrix.csv}};
\end{{axis}}\end{{tikzpicture}}
\caption{{Phase portrait on flat ground, preset {}, $\zeta={}$, $\rho={}$, $k_1={}$, $k_2={}$ (grey, \texttt{{flat-trajectories.csv}}), and the heteroclinic separatrices of the $k_2=0$ flow (red, \texttt{{flat-separatrix.csv}}): level {}, area {}.}}
\end{{figure}}
)", PresetTex(p), M(params_.zeta()), M(params_.rho()), M(k1), M(k2), N(sep.level), N(sep.area));
    Key("flat_separatrix_area", sep.area);
    Key("flat_separatrix_level", sep.level);
    // Equilibria of every preset.
    CsvTable eq({"preset", "k1", "alpha", "type_k2_0", "type_k2", "energy", "beta_ddot"},
                {Provenance(fmt::format("flat-ground equilibria at k1 = {:g} (x 1/rho for physical), k2 = {:g}", st_.k1, st_.k2))});
    tex_ += "\\begin{table}[H]\\centering\\begin{tabular}{llrllr}\\toprule\npreset & $k_1$ & $\\alpha$ & type ($k_2=0$) & type ($k_2>0$) & $\\mathcal E$\\\\\\midrule\n";
    for (Preset q : st_.presets) {
      const wip::Model mq = MakeModel(q);
      const double g = GainScale(q, params_.rho());
      const auto conservative = Equilibria(mq, Pd(st_.k1 * g, 0.0));
      const auto damped = Equilibria(mq, Pd(st_.k1 * g, st_.k2 * g));
      for (size_t i = 0; i < damped.size(); ++i) {
        const Equilibrium& e = damped[i];
        const std::string t0(i < conservative.size() ? ToString(conservative[i].type) : "");
        eq.AddTextRow({std::string(ToString(q)), FormatNumber(st_.k1 * g), FormatNumber(e.alpha), t0,
                       std::string(ToString(e.type)), FormatNumber(e.energy), FormatNumber(e.beta_ddot)});
        tex_ += fmt::format("{} & {} & {} & {} & {} & {}\\\\\n", PresetTex(q), N(st_.k1 * g), N(e.alpha, 12),
                            TexText(t0), TexText(std::string(ToString(e.type))), N(e.energy));
      }
      if (q == Preset::kPaper) {
        for (const Equilibrium& e : damped) {
          if (e.alpha > 0.1) Key("flat_saddle_alpha", e.alpha);
        }
      }
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{Equilibria on flat ground (\\texttt{flat-equilibria.csv}); types from the exact Jacobian, centres decided by the conservation law.}\\end{table}\n";
    Csv("flat-equilibria.csv", eq);
  }


  // ---- section 5: incline ----
  void SectionIncline() {
    const Preset p = Main();
    const double g = GainScale(p, params_.rho());
    const wip::Model m = MakeModel(p, wip::Incline{st_.eps});
    // The graphical solution: k1 alpha against N(alpha) / (2 f(alpha)) (EqForStabPointsOnSlantedLine).
    std::vector<std::string> cols = {"alpha", "rhs"};
    for (size_t i = 0; i < st_.k1_graphical.size(); ++i) cols.push_back(fmt::format("line{}", i));
    CsvTable gr(cols, {Provenance(fmt::format("incline stationary-point equation, preset {}, eps {:g}: k1 alpha = N/(2f)", ToString(p), st_.eps))});
    const Flow flow = Flow::Of(m, ControllerWith(Gains{}));
    for (int i = 0; i <= 400; ++i) {
      const double a = -1.5 + 3.0 * i / 400;
      const double co = std::cos(a - flow.sigma * flow.eps);  // theta (ERRATA.md 2.3)
      const double rhs = GravityTerm(flow, std::sin(a), co) / (2 * TorqueWeight(flow, co));
      std::vector<double> row = {a, rhs};
      for (double k1 : st_.k1_graphical) row.push_back(k1 * g * a);
      gr.AddRow(row);
    }
    Csv("incline-graphical.csv", gr);
    std::string lines;
    std::string counts;
    for (size_t i = 0; i < st_.k1_graphical.size(); ++i) {
      lines += fmt::format("\\addplot[blue,dashed] table[x=alpha,y=line{},col sep=comma,comment chars={{\\#}}] {{incline-graphical.csv}};\n", i);
      const auto eqs = Equilibria(m, Pd(st_.k1_graphical[i] * g, 0.0));
      counts += fmt::format("{}$k_1={}$: {} crossing{} at", i ? "; " : "", M(st_.k1_graphical[i] * g), eqs.size(), eqs.size() == 1 ? "" : "s");
      for (const auto& e : eqs) counts += " " + N(e.alpha, 8);
    }
    // The loops and a caught trajectory.
    const Controller c = Pd(st_.k1 * g, st_.k2 * g);
    const SeparatrixSummary sep = TraceSeparatrix(m, c.gains);
    CsvTable loop({"alpha", "alpha_dot"}, {Provenance(fmt::format("incline smaller homoclinic loop, preset {}, eps {:g}, k1 {:g}", ToString(p), st_.eps, st_.k1 * g))});
    for (const auto& q : sep.curve) loop.AddRow({q[0], q[1]});
    Csv("incline-loop.csv", loop);
    CsvTable other({"alpha", "alpha_dot"}, {Provenance("level set of the other saddle within |alpha| < pi/2")});
    for (const SeparatrixLoop& l : sep.loops) {
      if (l.bounds_region) continue;
      for (double sign : {1.0, -1.0}) {
        for (int i = 0; i <= 400; ++i) {
          const double a = -1.55 + 3.1 * i / 400;
          const double v = LevelSetSpeed(m, c.gains, l.level, a);
          other.AddRow({a, v >= 0 ? sign * v : NAN});
        }
        other.AddRow({NAN, NAN});
      }
    }
    Csv("incline-other-saddle.csv", other);
    CsvTable caught({"tau", "alpha", "alpha_dot"}, {Provenance(fmt::format("caught trajectory, k2 {:g}, from inside the loop", st_.k2 * g))});
    if (sep.found()) {
      SimulateOptions so;
      so.method = Method::kRk78;
      so.equations = Equations::kReduced;
      so.rtol = 1e-10;
      so.atol = 1e-12;
      so.tau_end = 150.0;
      so.dt_out = 0.1;
      State s0;
      s0.alpha = sep.center;
      s0.alpha_dot = 0.95 * sep.alpha_dot_max;
      for (const Sample& q : Simulate(m, c, s0, so).trajectory) caught.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
    }
    Csv("incline-caught.csv", caught);
    if (p == Preset::kPaper) claims_.incline_loop = sep;
    Key("incline_loop_area", sep.area);
    Key("incline_loop_level", sep.level);
    tex_ += fmt::format(R"(\section{{The incline (paper, section 5)}}
\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[width=0.42\textwidth,height=0.36\textwidth,xlabel=$\alpha$,ymin=-3,ymax=3,restrict y to domain=-20:20,unbounded coords=jump]
\addplot[red,thick] table[x=alpha,y=rhs,col sep=comma,comment chars={{\#}}] {{incline-graphical.csv}};
{}\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[width=0.42\textwidth,height=0.36\textwidth,xlabel=$\alpha$,ylabel=$\dot\alpha$,xmin=-1.6,xmax=1.6,ymin=-1.5,ymax=1.5,unbounded coords=jump]
\addplot[gray] table[x=alpha,y=alpha_dot,col sep=comma,comment chars={{\#}}] {{incline-other-saddle.csv}};
\addplot[blue] table[x=alpha,y=alpha_dot,col sep=comma,comment chars={{\#}}] {{incline-caught.csv}};
\addplot[red,thick] table[x=alpha,y=alpha_dot,col sep=comma,comment chars={{\#}}] {{incline-loop.csv}};
\end{{axis}}\end{{tikzpicture}}
\caption{{Left: graphical solution of the stationary-point equation on the incline, $\varepsilon={}$, preset {} (\texttt{{incline-graphical.csv}}): {}. Right: the smaller homoclinic loop (red, area {}, level {}), the other saddle's level set (grey) and a trajectory with $k_2={}$ caught from inside the loop (blue).}}
\end{{figure}}
)", lines, M(st_.eps), PresetTex(p), counts, N(sep.area), N(sep.level), M(st_.k2 * g));
    // Area of the smaller loop against eps for each preset, with the fold.
    CsvTable area({"preset", "eps", "kind", "area", "level", "alpha_dot_max"}, {Provenance(fmt::format("smaller-loop area against eps at k1 = {:g} (x 1/rho for physical)", st_.k1))});
    tex_ += "\\begin{table}[H]\\centering\\begin{tabular}{l" + std::string(st_.eps_table.size(), 'r') + "l}\\toprule\npreset";
    for (double e : st_.eps_table) tex_ += " & $\\varepsilon=" + fmt::format("{:g}", e) + "$";
    tex_ += " & fold $\\varepsilon_{\\max}$\\\\\\midrule\n";
    for (Preset q : st_.presets) {
      const double gq = GainScale(q, params_.rho());
      tex_ += PresetTex(q);
      for (double e : st_.eps_table) {
        const SeparatrixSummary s = TraceSeparatrix(MakeModel(q, wip::Incline{e}), Pd(st_.k1 * gq, 0.0).gains);
        area.AddTextRow({std::string(ToString(q)), FormatNumber(e), std::string(ToString(s.kind)),
                         FormatNumber(s.area), FormatNumber(s.level), FormatNumber(s.alpha_dot_max)});
        tex_ += " & " + (s.found() ? N(s.area, 8) : std::string("none"));
      }
      const auto folds = FindFolds(MakeModel(q), Pd(st_.k1 * gq, 0.0).gains, Parameter::kEps, 0.0, M_PI / 2 - 1e-6, 100);
      tex_ += " & " + (folds.empty() ? std::string("none up to $\\pi/2$") : N(folds.front().parameter)) + "\\\\\n";
      if (q == Preset::kPhysicalL && !folds.empty()) Key("eps_max_physical_l", folds.front().parameter);
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{Area of the region bounded by the smaller homoclinic loop (\\texttt{incline-area.csv}); "
            "$\\varepsilon=0$ is the heteroclinic region. The fold is where the centre and a saddle merge (solved exactly, $G=G'=0$).}\\end{table}\n";
    Csv("incline-area.csv", area);
    const auto fold = FindFolds(m, Pd(1.0, 0.0).gains, Parameter::kK1, 0.0, 4 * K1Threshold(m) + 1, 100);
    if (!fold.empty()) {
      Key("incline_k1_fold", fold.front().parameter);
      tex_ += fmt::format("On this incline three equilibria exist iff $k_1>{}$ (saddle-node at $\\alpha={}$).\n", M(fold.front().parameter), M(fold.front().alpha));
    }
  }

  // ---- PID: Routh-Hurwitz and the map ----
  void SectionPid() {
    const Preset p = Main();
    const wip::Model m = MakeModel(p);
    const auto& pg = st_.pid_gains;
    const Linearization l = Linearize(m, Pd(pg[0], pg[1], pg[2]));
    const PidConditions pc = PidStabilityConditions(m, {pg[0], pg[1], pg[2], 0.0});
    Key("pid_s", pc.s);
    Key("pid_k3_max", pc.k3_max);
    const std::vector<double> printed = {1.0, pg[1] * pc.s, pc.s - params_.zeta() / 2 - 1, pg[2] * pc.s};
    const auto printed_roots = PolynomialRoots(printed);
    CsvTable rh({"k1", "k2", "k3", "exact_hurwitz", "paper_condition", "agrees", "spectral_abscissa", "nonlinear"},
                {Provenance(fmt::format("PID Routh-Hurwitz, preset {}; nonlinear: reduced PID from alpha = 0.05, tau 400", ToString(p)))});
    tex_ += fmt::format(R"(\section{{PID: linearisation and Routh--Hurwitz}}
The exact characteristic polynomial at $(k_1,k_2,k_3)=({},{},{})$ is $\lambda^3+{}\lambda^2+{}\lambda+{}$ with roots {}, {}, {}. The paper's printed cubic (with $k_1$ lost) has roots {}, {}, {}.
Exact condition: $k_2>0$, $0<k_3<k_2(k_1S-\zeta/2-1)={}$ (paper: $k_3<k_2S={}$).
\begin{{table}}[H]\centering\begin{{tabular}}{{rrrllll}}\toprule
$k_1$ & $k_2$ & $k_3$ & exact & paper & spectral abscissa & nonlinear run\\\midrule
)", M(pg[0]), M(pg[1]), M(pg[2]), M(l.coefficients[1]), M(l.coefficients[2]), M(l.coefficients[3]),
                        Complex(l.roots[0]), Complex(l.roots[1]), Complex(l.roots[2]), Complex(printed_roots[0]),
                        Complex(printed_roots[1]), Complex(printed_roots[2]), M(pc.k3_max), M(pc.paper_k3_max));
    for (double k3 : {pg[2], 0.3, 0.45, 0.5}) {
      const Controller c = Pd(pg[0], pg[1], k3);
      const PidConditions q = PidStabilityConditions(m, c.gains);
      const Linearization lq = Linearize(m, c);
      SimulateOptions so;
      so.equations = Equations::kReduced;
      so.tau_end = 400.0;
      so.stop_when_caught = true;
      so.caught_radius = 1e-6;
      State s0;
      s0.alpha = 0.05;
      const SimulateSummary run = Simulate(m, c, s0, so);
      const std::string fate = run.termination == Termination::kCaught ? "converges"
                               : run.termination == Termination::kFell ? "diverges (falls)" : "undecided";
      rh.AddTextRow({FormatNumber(pg[0]), FormatNumber(pg[1]), FormatNumber(k3), q.hurwitz ? "stable" : "unstable",
                     q.paper_condition ? "stable" : "unstable", q.paper_agrees ? "yes" : "no",
                     FormatNumber(lq.spectral_abscissa), fate});
      tex_ += fmt::format("{} & {} & {} & {} & {} & {} & {}\\\\\n", N(pg[0]), N(pg[1]), N(k3), q.hurwitz ? "stable" : "unstable",
                          q.paper_condition ? "stable" : "unstable", N(lq.spectral_abscissa, 6), fate);
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{Routh--Hurwitz against the paper's condition (\\texttt{pid-routh-hurwitz.csv}); "
            "the nonlinear run confirms the exact verdict.}\\end{table}\n";
    Csv("pid-routh-hurwitz.csv", rh);
    MapOptions mo;
    mo.x = {Parameter::kK2, 0.0, st_.map_k2_max, st_.map_points};
    mo.y = {Parameter::kK3, 0.0, st_.map_k3_max, st_.map_points};
    mo.threads = o_.threads;
    const MapSummary ms = StabilityMap(m, Pd(pg[0], pg[1], pg[2]), mo);
    CsvTable map({"k2", "k3", "spectral_abscissa", "hurwitz"}, {Provenance(fmt::format("(k2, k3) stability map, k1 {:g}", pg[0]))});
    for (size_t iy = 0; iy < ms.ys.size(); ++iy) {
      for (size_t ix = 0; ix < ms.xs.size(); ++ix) {
        const size_t i = iy * ms.xs.size() + ix;
        map.AddRow({ms.xs[ix], ms.ys[iy], std::isfinite(ms.spectral_abscissa[i]) ? std::min(ms.spectral_abscissa[i], 0.5) : 0.5,
                    static_cast<double>(ms.hurwitz[i])});
      }
    }
    Csv("pid-map.csv", map);
    std::vector<std::array<double, 2>> boundary = ms.boundary;
    std::sort(boundary.begin(), boundary.end());
    CsvTable b({"k2", "k3"}, {Provenance("traced stability boundary (spectral abscissa = 0)")});
    for (const auto& q : boundary) b.AddRow({q[0], q[1]});
    Csv("pid-map-boundary.csv", b);
    Key("pid_map_stable_fraction", ms.stable_fraction);
    tex_ += fmt::format(R"(\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[width=0.6\textwidth,height=0.5\textwidth,xlabel=$k_2$,ylabel=$k_3$,colorbar,view={{0}}{{90}},xmin=0,xmax={},ymin=0,ymax={}]
\addplot[matrix plot*,mesh/cols={},point meta=explicit] table[x=k2,y=k3,meta=spectral_abscissa,col sep=comma,comment chars={{\#}}] {{pid-map.csv}};
\addplot[only marks,mark=*,mark size=0.6pt,white] table[x=k2,y=k3,col sep=comma,comment chars={{\#}}] {{pid-map-boundary.csv}};
\addplot[black,dashed,domain=0:{}] {{{}*x}};
\end{{axis}}\end{{tikzpicture}}
\caption{{Spectral abscissa of the linearised PID loop over $(k_2,k_3)$ at $k_1={}$ (\texttt{{pid-map.csv}}, capped at 0.5), the traced boundary (white, \texttt{{pid-map-boundary.csv}}) on the exact line $k_3={}k_2$, and the paper's bound $k_3<{}k_2$ (dashed). Stable fraction {}.}}
\end{{figure}}
)", st_.map_k2_max, st_.map_k3_max, st_.map_points, st_.map_k2_max, pc.s, M(pg[0]), M(pg[0] * pc.s - params_.zeta() / 2 - 1), M(pc.s), N(ms.stable_fraction, 4));
  }

  // ---- section 6: soft ground ----
  void SectionSoft() {
    const Preset p = Main();
    const double g = GainScale(p, params_.rho());
    // Branch curves: k1 alpha against (N - phi cos a)/(2 f) for s = +-1.
    const wip::Model mb = MakeModel(p, wip::Soft{st_.nu_branches});
    const Flow flow = Flow::Of(mb, ControllerWith(Gains{}));
    const double k1 = st_.soft_pd_gains[0] * g;
    CsvTable br({"alpha", "rhs_plus", "rhs_minus", "k1_alpha"}, {Provenance(fmt::format("soft branch curves, nu {:g}, k1 {:g}", st_.nu_branches, k1))});
    for (int i = 0; i <= 400; ++i) {
      const double a = -1.5 + 3.0 * i / 400;
      const double co = std::cos(a);  // flat: theta = alpha
      // G = 0 with h = k1 alpha on the branch phi = -s nu: k1 alpha = (N - phi cos a) / (2 f).
      const double n = GravityTerm(flow, std::sin(a), co), f = TorqueWeight(flow, co);
      br.AddRow({a, (n + st_.nu_branches * co) / (2 * f), (n - st_.nu_branches * co) / (2 * f),
                 k1 * a});
    }
    Csv("soft-branches.csv", br);
    CsvTable bt({"branch", "alpha", "type", "beta_ddot", "virtual"}, {Provenance(fmt::format("soft branch equilibria, nu {:g}", st_.nu_branches))});
    std::string branch_rows;
    for (int s : {1, -1}) {
      for (const BranchEquilibrium& e : BranchEquilibria(mb, Pd(k1, st_.soft_pd_gains[1] * g), s)) {
        ++(e.equilibrium.certified ? certified_roots_ : undecided_cells_);
        bt.AddTextRow({std::to_string(s), FormatNumber(e.equilibrium.alpha), std::string(ToString(e.equilibrium.type)),
                       FormatNumber(e.equilibrium.beta_ddot), e.is_virtual ? "1" : "0"});
        branch_rows += fmt::format("${:+d}$ & {} & {} & {} & {}\\\\\n", s, N(e.equilibrium.alpha), TexText(std::string(ToString(e.equilibrium.type))),
                                   N(e.equilibrium.beta_ddot, 6), e.is_virtual ? "virtual" : "");
      }
    }
    Csv("soft-branch-equilibria.csv", bt);
    // PD on soft ground.
    const wip::Model mpd = MakeModel(p, wip::Soft{st_.nu_pd});
    const Controller cpd = Pd(st_.soft_pd_gains[0] * g, st_.soft_pd_gains[1] * g, st_.soft_pd_gains[2] * g);
    SoftOptions so;
    so.tau_end = 200.0;
    so.dt_out = 0.25;
    const SoftSummary pd = SimulateSoft(mpd, cpd, {-0.1, -0.1, 0.0, 0.1, 0.0}, so);
    CsvTable pdt({"tau", "alpha", "beta", "beta_dot", "mode"}, {Provenance(fmt::format("PD on soft ground, nu {:g}, filippov rtol 1e-10", st_.nu_pd))});
    for (size_t i = 0; i < pd.trajectory.size(); ++i) {
      const auto& q = pd.trajectory[i];
      pdt.AddRow({q.tau, q.state.alpha, q.state.beta, q.state.beta_dot, static_cast<double>(pd.trajectory_modes[i])});
    }
    Csv("soft-pd.csv", pdt);
    const double pd_accel = (HoldingFriction(mpd, cpd, pd.final) - st_.nu_pd * pd.final_mode) / SoftDeterminant(mpd, pd.final.alpha);
    Key("soft_pd_beta_ddot", pd_accel);
    // Least-squares line fit of beta on [100, 200]: beta is quadratic, not linear.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const auto& q : pd.trajectory) {
      if (q.tau < 100) continue;
      sx += q.tau; sy += q.state.beta; sxx += q.tau * q.tau; sxy += q.tau * q.state.beta; ++n;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
    double residual = 0.0;
    for (const auto& q : pd.trajectory) {
      if (q.tau >= 100) residual = std::max(residual, std::fabs(q.state.beta - (slope * q.tau + icpt)));
    }
    Key("soft_pd_linear_fit_residual", residual);
    claims_.soft_pd_alpha_dot_final = pd.final.alpha_dot;
    claims_.soft_pd_final_mode = pd.final_mode;
    claims_.soft_pd_beta_ddot = pd.final_mode != 0 ? pd_accel : 0.0;
    for (const auto& q : pd.trajectory) {
      if (q.tau >= 100) claims_.soft_pd_beta_window.push_back({q.tau, q.state.beta});
    }
    claims_.soft_preset = p;
    claims_.soft_gain_scale = g;
    // PID on soft ground.
    const wip::Model mpid = MakeModel(p, wip::Soft{st_.nu_pid});
    const Controller cpid = Pd(st_.soft_pid_gains[0] * g, st_.soft_pid_gains[1] * g, st_.soft_pid_gains[2] * g);
    so.tau_end = st_.soft_tau;
    so.dt_out = 1.0;
    const State ic{-0.1, -0.1, 0.0, 0.0, 0.0};
    const SoftSummary pid = SimulateSoft(mpid, cpid, ic, so);
    CsvTable pt({"tau", "alpha", "alpha_dot", "A", "beta", "beta_dot", "mode"}, {Provenance(fmt::format("PID on soft ground, nu {:g}, filippov rtol 1e-10", st_.nu_pid))});
    for (size_t i = 0; i < pid.trajectory.size(); ++i) {
      const auto& q = pid.trajectory[i];
      pt.AddRow({q.tau, q.state.alpha, q.state.alpha_dot, q.state.A, q.state.beta, q.state.beta_dot, static_cast<double>(pid.trajectory_modes[i])});
    }
    Csv("soft-pid.csv", pt);
    CycleOptions co;
    co.threads = o_.threads;
    co.noise = 1e-5;
    co.noise_runs = 8;
    co.noise_horizon = 2000.0;
    cycle_ = AnalyseCycle(mpid, cpid, ic, co);
    inclusion_ = CheckBranchFixedPoint(mpid, cpid);
    claims_.inclusion = inclusion_;
    claims_.cycle = cycle_;
    claims_.soft_computed = true;
    Key("soft_A_plus", inclusion_.A_branch);
    Key("soft_first_stick_entry", cycle_.first_stick_entry);
    Key("soft_first_switch", cycle_.first_switch);
    Key("soft_stick_dwell", cycle_.stick_dwell);
    Key("soft_cycle_period", cycle_.period);
    // Zoom at the first switch, and one cycle in the phase planes.
    SoftOptions zoom = so;
    zoom.tau_end = cycle_.first_switch + 15.0;
    zoom.dt_out = 0.05;
    const SoftSummary z = SimulateSoft(mpid, cpid, ic, zoom);
    CsvTable zt({"tau", "alpha", "alpha_dot", "A", "beta_dot", "mode"}, {Provenance("PID on soft ground, zoom at the first stick phase")});
    for (size_t i = 0; i < z.trajectory.size(); ++i) {
      const auto& q = z.trajectory[i];
      if (q.tau < cycle_.first_stick_entry - 10.0) continue;
      zt.AddRow({q.tau, q.state.alpha, q.state.alpha_dot, q.state.A, q.state.beta_dot, static_cast<double>(z.trajectory_modes[i])});
    }
    Csv("soft-pid-zoom.csv", zt);
    CsvTable cyc({"alpha", "alpha_dot", "beta", "beta_dot"}, {Provenance("the stick-slip limit cycle, one period after the transient")});
    if (cycle_.periodic && cycle_.switch_times.size() >= 3) {
      const double t0 = cycle_.switch_times[cycle_.switch_times.size() - 3];
      SoftOptions last = so;
      last.tau_end = t0 + cycle_.period;
      last.dt_out = 0.5;
      const SoftSummary lc = SimulateSoft(mpid, cpid, ic, last);
      for (const auto& q : lc.trajectory) {
        if (q.tau >= t0) cyc.AddRow({q.state.alpha, q.state.alpha_dot, q.state.beta, q.state.beta_dot});
      }
    }
    Csv("soft-cycle.csv", cyc);
    const std::string axis = "width=0.42\\textwidth,height=0.28\\textwidth,xlabel=$\\tau$";
    const std::string tbl = "col sep=comma,comment chars={\\#}";
    tex_ += "\\section{Soft ground (paper, section 6)}\n";
    tex_ += fmt::format(R"(\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[width=0.6\textwidth,height=0.4\textwidth,xlabel=$\alpha$,ymin=-3,ymax=3,restrict y to domain=-20:20,unbounded coords=jump,legend pos=north west]
\addplot[red] table[x=alpha,y=rhs_plus,{0}] {{soft-branches.csv}}; \addlegendentry{{$s=+1$}}
\addplot[blue] table[x=alpha,y=rhs_minus,{0}] {{soft-branches.csv}}; \addlegendentry{{$s=-1$}}
\addplot[black,dashed] table[x=alpha,y=k1_alpha,{0}] {{soft-branches.csv}}; \addlegendentry{{$k_1\alpha$}}
\end{{axis}}\end{{tikzpicture}}
\caption{{Branch curves on soft ground, $\nu={1}$ (\texttt{{soft-branches.csv}}): the stationary points of the slip branches $\mathrm{{sgn}}\,\dot\beta=s$ are the crossings with $k_1\alpha$.}}
\end{{figure}}
\begin{{table}}[H]\centering\begin{{tabular}}{{rrlrl}}\toprule $s$ & $\alpha$ & type & $\ddot\beta$ & \\\midrule
{2}\bottomrule\end{{tabular}}\caption{{Branch equilibria (\texttt{{soft-branch-equilibria.csv}}); a root is virtual where $\ddot\beta$ has the wrong sign for its branch.}}\end{{table}}
\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[{3},ylabel=$\alpha$]\addplot[red] table[x=tau,y=alpha,{0}] {{soft-pd.csv}};\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[{3},ylabel=$\beta$]\addplot[blue] table[x=tau,y=beta,{0}] {{soft-pd.csv}};\end{{axis}}\end{{tikzpicture}}
\caption{{PD on soft ground, $\nu={4}$ (\texttt{{soft-pd.csv}}): $\alpha\to\alpha_0^-$ while the wheel accelerates for ever, $\ddot\beta\to{5}$; $\beta$ is quadratic in $\tau$ (best line on $[100,200]$ misses by {6} rad), not linear as the paper's caption says.}}
\end{{figure}}
)", tbl, M(st_.nu_branches), branch_rows, axis, M(st_.nu_pd), M(pd_accel), N(residual, 4));
    tex_ += fmt::format(R"(\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$\alpha$]\addplot[red] table[x=tau,y=alpha,{1}] {{soft-pid.csv}};\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$\dot\alpha$]\addplot[red] table[x=tau,y=alpha_dot,{1}] {{soft-pid.csv}};\end{{axis}}\end{{tikzpicture}}
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$A$]\addplot[black] table[x=tau,y=A,{1}] {{soft-pid.csv}};\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$\dot\beta$]\addplot[blue] table[x=tau,y=beta_dot,{1}] {{soft-pid.csv}};\end{{axis}}\end{{tikzpicture}}
\caption{{PID on soft ground, $\nu={2}$, exact event-driven solution (\texttt{{soft-pid.csv}}).}}
\end{{figure}}
\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$\alpha$]\addplot[red] table[x=tau,y=alpha,{1}] {{soft-pid-zoom.csv}};\addplot[black] table[x=tau,y=A,{1}] {{soft-pid-zoom.csv}};\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[{0},ylabel=$\dot\beta$]\addplot[blue] table[x=tau,y=beta_dot,{1}] {{soft-pid-zoom.csv}};\end{{axis}}\end{{tikzpicture}}
\caption{{Zoom at the first stick phase (\texttt{{soft-pid-zoom.csv}}; $\alpha$ red, $A$ black): the wheel sticks at $\tau={3}$ and breaks loose at $\tau={4}$, deterministically.}}
\end{{figure}}
\begin{{figure}}[H]\centering
\begin{{tikzpicture}}\begin{{axis}}[width=0.42\textwidth,height=0.36\textwidth,xlabel=$\alpha$,ylabel=$\dot\alpha$]\addplot[red] table[x=alpha,y=alpha_dot,{1}] {{soft-cycle.csv}};\end{{axis}}\end{{tikzpicture}}\hfill
\begin{{tikzpicture}}\begin{{axis}}[width=0.42\textwidth,height=0.36\textwidth,xlabel=$\beta$,ylabel=$\dot\beta$]\addplot[blue] table[x=beta,y=beta_dot,{1}] {{soft-cycle.csv}};\end{{axis}}\end{{tikzpicture}}
\caption{{The stick--slip limit cycle in the $(\alpha,\dot\alpha)$ and $(\beta,\dot\beta)$ planes (\texttt{{soft-cycle.csv}}): period {5}, stick dwell {6}, contraction between cycles {7}.}}
\end{{figure}}
)", axis, tbl, M(st_.nu_pid), M(cycle_.first_stick_entry), M(cycle_.first_switch), N(cycle_.period), N(cycle_.stick_dwell), N(cycle_.contraction, 3));
    CsvTable ct({"quantity", "value"}, {Provenance(fmt::format("PID cycle on soft ground, nu {:g}; noise 8 runs of 1e-5 kicks", st_.nu_pid))});
    const std::vector<std::pair<std::string, double>> rows = {
        {"A_plus", inclusion_.A_branch}, {"slip_beta_ddot_at_A_plus", inclusion_.slip_beta_ddot},
        {"stick_alpha_ddot_at_A_plus", inclusion_.stick_alpha_ddot}, {"f_over_nu_at_A_plus", inclusion_.f_over_nu},
        {"first_stick_entry", cycle_.first_stick_entry}, {"first_switch", cycle_.first_switch},
        {"stick_dwell", cycle_.stick_dwell}, {"period", cycle_.period}, {"alpha_max", cycle_.alpha.hi},
        {"beta_dot_max", cycle_.beta_dot.hi}, {"noise_switch_time_mean", cycle_.switch_time_mean},
        {"noise_switch_time_std", cycle_.switch_time_std}};
    tex_ += "\\begin{table}[H]\\centering\\begin{tabular}{lr}\\toprule quantity & value\\\\\\midrule\n";
    for (const auto& [name, value] : rows) {
      ct.AddTextRow({name, FormatNumber(value)});
      tex_ += fmt::format("{} & {}\\\\\n", TexText(name), N(value));
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{The PID on soft ground (\\texttt{soft-cycle-summary.csv}). $A^+$ is only a fixed point of the slip branch: there the wheel still decelerates, and in stick the integral torque tips the body, so the upright is no equilibrium of the inclusion.}\\end{table}\n";
    Csv("soft-cycle-summary.csv", ct);
  }

  // ---- the physical presets side by side ----
  void SectionPhysical() {
    CsvTable t({"preset", "k1", "k2", "k3", "k1_threshold", "flat_area", "incline_area", "pid_hurwitz", "pid_abscissa", "soft_period"},
               {Provenance("the presets side by side; physical at the paper's gains / rho")});
    tex_ += "\\section{The physical presets beside the paper's}\n\\begin{table}[H]\\centering\\begin{tabular}{lrrrrlr}\\toprule\n"
            "preset & $k_1$ & $k_1^*$ & flat area & incline area & PID & soft period\\\\\\midrule\n";
    for (Preset p : st_.presets) {
      const double g = GainScale(p, params_.rho());
      const wip::Model flat = MakeModel(p);
      const SeparatrixSummary sf = TraceSeparatrix(flat, Pd(st_.k1 * g, 0.0).gains);
      const SeparatrixSummary si = TraceSeparatrix(MakeModel(p, wip::Incline{st_.eps}), Pd(st_.k1 * g, 0.0).gains);
      const auto& pg = st_.pid_gains;
      const Linearization l = Linearize(flat, Pd(pg[0] * g, pg[1] * g, pg[2] * g));
      const bool hurwitz = RouthHurwitz(l.coefficients).hurwitz;
      CycleOptions co;
      co.threads = o_.threads;
      const CycleSummary c = AnalyseCycle(MakeModel(p, wip::Soft{st_.nu_pid}), Pd(st_.soft_pid_gains[0] * g, st_.soft_pid_gains[1] * g, st_.soft_pid_gains[2] * g),
                                          {-0.1, -0.1, 0.0, 0.0, 0.0}, co);
      t.AddTextRow({std::string(ToString(p)), FormatNumber(st_.k1 * g), FormatNumber(pg[1] * g), FormatNumber(pg[2] * g),
                    FormatNumber(K1Threshold(flat)), FormatNumber(sf.area), FormatNumber(si.area), hurwitz ? "1" : "0",
                    FormatNumber(l.spectral_abscissa), c.periodic ? FormatNumber(c.period) : kNone});
      tex_ += fmt::format("{} & {} & {} & {} & {} & {} & {}\\\\\n", PresetTex(p), N(st_.k1 * g, 6), N(K1Threshold(flat), 8),
                          sf.found() ? N(sf.area, 8) : "none", si.found() ? N(si.area, 8) : "none",
                          hurwitz ? "stable" : "unstable", c.periodic ? N(c.period, 8) : "--");
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{The same analyses for each preset (\\texttt{presets-compared.csv}); \\texttt{physical} "
            "runs at the paper's gains divided by $\\rho$, where it acts as \\texttt{physical-l} does at the paper's gains. "
            "The paper's numbers hold only for its own (non-physical) system.}\\end{table}\n";
    Csv("presets-compared.csv", t);
  }

  // ---- tuning ----
  void SectionTuning() {
    if (!st_.tuning) return;
    const wip::Model m = MakeModel(Main());
    const auto& pg = st_.pid_gains;
    Controller c = Pd(pg[0], pg[1], pg[2]);
    c.torque_limit = 2.0;
    c.wheel_speed_limit = 10.0;
    CsvTable t({"objective", "k1", "k2", "k3", "optimum", "paper", "evaluations"},
               {Provenance(fmt::format("NLopt ISRES + COBYLA, seed {}, {} evaluations each; ise with |h| <= 2, |beta'| <= 10", st_.tuning_seed, st_.tuning_evaluations))});
    tex_ += "\\section{Tuning}\n\\begin{table}[H]\\centering\\begin{tabular}{lrrrrrr}\\toprule\nobjective & $k_1$ & $k_2$ & $k_3$ & optimum & paper's gains & evaluations\\\\\\midrule\n";
    for (TuneObjective obj : {TuneObjective::kDecay, TuneObjective::kIse}) {
      TuneOptions o;
      o.objective = obj;
      o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.01, 2.0}, {Parameter::kK3, 0.0, 1.0}};
      o.seed = st_.tuning_seed;
      o.global_evaluations = st_.tuning_evaluations * 2 / 3;
      o.local_evaluations = st_.tuning_evaluations / 3;
      const TuneSummary s = Tune(m, c, o);
      t.AddTextRow({std::string(ToString(obj)), FormatNumber(s.gains.k1), FormatNumber(s.gains.k2), FormatNumber(s.gains.k3),
                    FormatNumber(s.objective), FormatNumber(s.paper_objective), std::to_string(s.evaluations)});
      tex_ += fmt::format("{} & {} & {} & {} & {} & {} & {}\\\\\n", ToString(obj), N(s.gains.k1, 6), N(s.gains.k2, 6), N(s.gains.k3, 6),
                          N(s.objective, 8), N(s.paper_objective, 8), s.evaluations);
      Key(fmt::format("tune_{}_optimum", ToString(obj)), s.objective);
    }
    tex_ += "\\bottomrule\\end{tabular}\\caption{Gains tuned for the fastest decay (spectral abscissa, damping ratio $\\geq0.2$) and for the smallest "
            "$\\sum\\int\\alpha^2$ from tilts 0.1, 0.2, 0.3 within the torque and wheel-speed limits (\\texttt{tuning.csv}).}\\end{table}\n";
    Csv("tuning.csv", t);
  }

  // ---- errata: the symbolic layer's derivation and its verdicts on the paper ----
  void SectionErrata() {
    tex_ += "\\section{The derivation, and the paper's equations checked}\n"
            "The symbolic layer (\\texttt{wip derive}) derives the equations of motion from the Lagrangian of the paper's section 2 "
            "with GiNaC, instantiates the library's own right-hand sides and conservation laws on symbolic expressions, and proves "
            "them equal (every check below is an exact simplification to zero, or agreement to $10^{-13}$ at random states).\n";
    CsvTable proofs({"preset", "surface", "check", "passed", "difference"},
                    {Provenance("the library proved against the derivation (wip derive)")});
    int total = 0, passed = 0;
    for (Preset preset : {Preset::kPaper, Preset::kPhysical}) {
      for (SymbolicSurface surface : {SymbolicSurface::kFlat, SymbolicSurface::kIncline}) {
        DeriveOptions o;
        o.preset = preset;
        o.surface = surface;
        o.random_states = 200;
        const Derivation d = Derive(o);
        if (surface == SymbolicSurface::kIncline) tex_ += DerivationLatex(d);
        for (const SymbolicCheck& c : d.checks) {
          std::string name = c.name;
          std::replace(name.begin(), name.end(), ',', ';');
          proofs.AddTextRow({std::string(ToString(preset)), std::string(ToString(surface)), name,
                             c.passed ? "1" : "0", c.difference});
          ++total;
          passed += c.passed ? 1 : 0;
        }
      }
    }
    Key("symbolic_checks", total);
    Key("symbolic_checks_passed", passed);
    Csv("derivation-checks.csv", proofs);

    const std::vector<PaperVerdict> verdicts = CheckPaper();
    CsvTable t({"equation", "errata", "reference", "verdict", "agrees_with_paper_model", "agrees_with_physics"},
               {Provenance("the paper's printed equations checked against the derivation (wip derive --check-paper)")});
    int wrong = 0;
    for (const PaperVerdict& v : verdicts) {
      auto clean = [](std::string x) {
        std::replace(x.begin(), x.end(), ',', ';');
        return x;
      };
      t.AddTextRow({clean(v.name()), clean(v.errata), v.reference, std::string(ToString(v.verdict)),
                    v.agrees_with_paper_model ? "1" : "0", v.agrees_with_physics ? "1" : "0"});
      wrong += v.verdict == Verdict::kAgrees ? 0 : 1;
    }
    Key("paper_equations_checked", static_cast<double>(verdicts.size()));
    Key("paper_equations_flagged", wrong);
    tex_ += fmt::format("\\subsection{{The paper as printed}}\n{} displayed equations of the paper are entered as printed; {} of them "
                        "differ from the derivation. Where the paper is wrong the table shows both the printed form and what the derivation gives.\n",
                        verdicts.size(), wrong);
    tex_ += PaperChecksLatex(verdicts);
    Csv("errata.csv", t);
  }

  // ---- claims: each a computation over the results above (claims.h) ----
  void SectionClaims() {
    claims_.params = params_;
    claims_.k1 = st_.k1;
    claims_.k2 = st_.k2;
    claims_.eps = st_.eps;
    claims_.pid_gains = st_.pid_gains;
    claims_.soft_pid_gains = st_.soft_pid_gains;
    claims_.nu_pid = st_.nu_pid;
    if (!(Main() == Preset::kPaper && claims_.incline_loop.found())) {
      claims_.incline_loop = TraceSeparatrix(MakeModel(Preset::kPaper, wip::Incline{st_.eps}), Pd(st_.k1, 0.0).gains);
    }
    const std::vector<Claim> claims = EvaluateClaims(claims_);
    CsvTable t({"id", "claim", "verdict", "qualifier", "evidence"}, {Provenance("the paper's claims, each verdict computed (claims.h)")});
    tex_ += "\\section{The paper's claims, checked}\nEach verdict below is computed: the numbers behind it come from the toolkit, "
            "not from the formula the claim states; \\emph{does not apply} means the claim's premise fails at this study's parameters.\n"
            "{\\small\\begin{longtable}{>{\\raggedright}p{0.3\\textwidth}>{\\raggedright}p{0.13\\textwidth}>{\\raggedright\\arraybackslash}p{0.49\\textwidth}}\\toprule\n"
            "claim & verdict & the numbers behind it\\\\\\midrule\\endhead\n";
    for (const Claim& c : claims) {
      std::string numbers, csv_numbers;
      for (const ClaimNumber& n : c.evidence) {
        numbers += (numbers.empty() ? "" : ", ") + std::string("$") + n.name_tex + "=" + M(n.value) + "$";
        csv_numbers += (csv_numbers.empty() ? "" : " ") + n.name + "=" + FormatNumber(n.value);
      }
      const std::string verdict = std::string(ToString(c.verdict)) + (c.qualifier.empty() ? "" : " (" + c.qualifier + ")");
      tex_ += fmt::format("{} & {} & {}: {}\\\\\n", c.statement, TexText(verdict), c.reason, numbers);
      auto clean = [](std::string x) {
        std::replace(x.begin(), x.end(), ',', ';');
        return x;
      };
      t.AddTextRow({c.id, clean(c.statement), std::string(ToString(c.verdict)), clean(c.qualifier), csv_numbers});
    }
    tex_ += "\\bottomrule\\caption{The paper's claims and the toolkit's computed verdicts (\\texttt{claims.csv}).}\\end{longtable}}\n";
    Csv("claims.csv", t);
  }

  // The certified equilibria of a table, counted for key-numbers.csv (certify.h).
  std::vector<Equilibrium> Equilibria(const wip::Model& m, const Controller& c) {
    const EquilibriaSummary s = FindEquilibria(m, c);
    certified_roots_ += static_cast<long>(s.equilibria.size() - s.undecided.size());
    undecided_cells_ += static_cast<long>(s.undecided.size());
    return s.equilibria;
  }

  void WriteKeyNumbers() {
    Key("equilibria_certified_roots", static_cast<double>(certified_roots_));
    Key("equilibria_undecided_cells", static_cast<double>(undecided_cells_));
    CsvTable t({"name", "value"}, {Provenance("key numbers of the report")});
    for (const auto& [k, v] : summary_.key_numbers) t.AddTextRow({k, FormatNumber(v)});
    Csv("key-numbers.csv", t);
  }

  void WriteTex() {
    std::string doc = fmt::format("% {}\n", Provenance("report.tex"));
    doc += R"(\documentclass[a4paper,10pt]{article}
\usepackage[margin=2cm]{geometry}
)";
    doc += CommonPreamble();
    doc += R"(\usepackage{amsmath,amssymb,array,booktabs,longtable,float,graphicx,tikz,pgfplots}
\usepgfplotslibrary{colormaps}
\pgfplotsset{compat=1.17}
\usepackage[hidelinks]{hyperref}
\floatplacement{figure}{H}\floatplacement{table}{H}
)";
    doc += "\\title{" + st_.title + "}\n\\author{generated by \\texttt{wip " + std::string(LibraryVersion()) + "} from \\texttt{" +
           TexText(fs::path(st_.source).filename().string()) + "}}\n\\date{}\n\\begin{document}\\maketitle\n";
    doc += "\\begin{abstract}Every figure and table below is computed by the toolkit from the study file and written as CSV beside this file; "
           "the paper's own system (preset \\texttt{paper}) is compared with two physically consistent presets. Where the paper is wrong the "
           "report says so and shows both.\\end{abstract}\n";
    doc += tex_;
    doc += "\\end{document}\n";
    WriteFileAtomically((fs::path(o_.out_dir) / "report.tex").string(), doc);
    summary_.files.push_back("report.tex");
  }

  void BuildPdf() {
    if (!TexAvailable()) {
      summary_.pdf_message = "pdflatex not found: report.tex and the CSVs are written, no PDF";
      return;
    }
    // Build in a private directory, then move the PDF in: an interrupted TeX run leaves no file.
    const fs::path build = fs::path(o_.out_dir) / fmt::format(".latex.{}", static_cast<long>(::getpid()));
    fs::create_directories(build);
    for (const std::string& f : summary_.files) fs::copy_file(fs::path(o_.out_dir) / f, build / f, fs::copy_options::overwrite_existing);
    const int rc = RunPdflatex(build, "report");
    if (rc == 0 && fs::exists(build / "report.pdf")) {
      const LatexLog log = ReadLatexLog(build / "report.log");
      summary_.overfull_boxes = log.overfull_boxes;
      summary_.undefined_references = log.undefined_references;
      fs::rename(build / "report.pdf", fs::path(o_.out_dir) / "report.pdf");
      summary_.files.push_back("report.pdf");
      summary_.pdf_built = true;
    } else {
      // Keep the log for the user; report its first error line.
      const fs::path log = fs::path(o_.out_dir) / "report.latex.log";
      if (fs::exists(build / "latex.log")) {
        fs::copy_file(build / "latex.log", log, fs::copy_options::overwrite_existing);
        summary_.files.push_back("report.latex.log");  // in the manifest, so a rerun may replace it
      }
      summary_.pdf_message = "pdflatex failed: see report.latex.log";
    }
    fs::remove_all(build);
  }

  const Study& st_;
  const ReportOptions& o_;
  const ProgressCallback& progress_;
  Params params_;
  std::string tex_;
  ReportSummary summary_;
  CycleSummary cycle_;
  InclusionCheck inclusion_;
  ClaimInputs claims_;  // what the sections computed that the claims read
  long certified_roots_ = 0, undecided_cells_ = 0;
};

}  // namespace

namespace {

// The directory a report goes to, absolute and without a trailing separator.
// A symlink is followed (its target is replaced, the link kept), a dangling one too.
fs::path ReportTarget(const std::string& out_dir) {
  std::string given = out_dir;
  while (given.size() > 1 && given.back() == '/') given.pop_back();
  fs::path target = fs::weakly_canonical(fs::absolute(FinalTarget(given)));
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec));
  const auto [end, unused] = std::mismatch(target.begin(), target.end(), cwd.begin(), cwd.end());
  if (target.filename().empty() || target == target.root_path() || end == target.end()) {
    throw invalid_argument("out", fmt::format("out = '{}' is the current directory, holds it or is "
                                              "the root: allowed a directory of its own, such as "
                                              "report/", out_dir));
  }
  return target;
}

// The files a previous report's manifest lists (empty when there is no manifest).
std::set<std::string> ManifestFiles(const fs::path& dir) {
  std::set<std::string> files;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(dir / kReportManifest, ec))) return files;
  std::ifstream in(dir / kReportManifest);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') files.insert(line);
  }
  return files;
}

}  // namespace

namespace {
// Throws unless `dir` holds only regular files its manifest lists (and the manifest).
void RequireOnlyReportFiles(const fs::path& dir, const std::string& out_dir) {
  const std::set<std::string> listed = ManifestFiles(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool regular = fs::is_regular_file(e.symlink_status());
    if (!regular || !(name == kReportManifest || listed.count(name))) {
      throw invalid_argument("out", fmt::format("out = '{}' holds '{}', which no previous report's "
                                                "{} lists as a file: allowed a new or empty "
                                                "directory, or a previous wip report (your files are "
                                                "never deleted)", out_dir, name, kReportManifest));
    }
  }
}
}  // namespace

void RequireReplaceableReport(const std::string& out_dir) {
  if (out_dir.empty()) throw invalid_argument("out", "out = '' is empty: allowed a directory path");
  const fs::path target = ReportTarget(out_dir);
  std::error_code ec;
  if (fs::exists(target, ec)) {
    RequireWritableDirectory("out", target.string());
    RequireWritableDirectory("out", target.parent_path().string());  // the new one is built beside it
    RequireOnlyReportFiles(target, out_dir);
    return;
  }
  // A new report directory: its parent must exist and be writable, as for every output file.
  if (!fs::is_directory(target.parent_path(), ec)) {
    throw invalid_argument("out", fmt::format("out = '{}': directory '{}' does not exist: allowed a path "
                                              "in an existing, writable directory", out_dir,
                                              target.parent_path().string()));
  }
  RequireWritableDirectory("out", target.parent_path().string());
}

ReportSummary WriteReport(const Study& study, const ReportOptions& options,
                          const ProgressCallback& progress) {
  if (options.out_dir.empty()) throw invalid_argument("out", "out is missing: allowed --out DIR");
  ValidateThreads(options.threads);
  ValidateStudy(study);  // the study as a whole, before anything is written
  RequireReplaceableReport(options.out_dir);
  // Built in a guarded directory beside the target, then moved into place: an error or a signal
  // leaves no part of a report, and a previous report is replaced only once the new one is whole.
  const fs::path target = ReportTarget(options.out_dir);
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  TemporaryGuard staging((target.parent_path() / ("." + target.filename().string() + ".wip-new." + pid)).string());
  fs::create_directory(staging.path());
  ReportOptions staged = options;
  staged.out_dir = staging.path();
  Builder b(study, staged, progress);
  ReportSummary summary = b.Run();
  std::string manifest = fmt::format("# wip {} report of {}: the files of this report. wip report --out "
                                     "replaces this directory only while it holds nothing else.\n",
                                     LibraryVersion(), fs::path(study.source).filename().string());
  summary.files.push_back(kReportManifest);
  for (const std::string& f : summary.files) manifest += f + "\n";
  WriteFileAtomically((fs::path(staging.path()) / kReportManifest).string(), manifest);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target, ec))) {
    // Move the previous report aside (renamed back on any failure or signal), judge it again (a
    // file may have appeared during the run), put the new one in, then delete the old.
    const fs::path old = target.parent_path() / ("." + target.filename().string() + ".wip-old." + pid);
    fs::rename(target, old);
    RestoreGuard restore(old.string(), target.string());
    RequireOnlyReportFiles(old, options.out_dir);
    if (std::rename(staging.path().c_str(), target.c_str()) != 0) {
      throw std::runtime_error(fmt::format("cannot move the new report into {}", target.string()));
    }
    staging.Release();
    restore.Release();
    TemporaryGuard previous(old.string());  // removed now, or by a signal
  } else {
    fs::rename(staging.path(), target);
    staging.Release();
  }
  return summary;
}

}  // namespace wip

namespace wip {

std::string DerivationLatex(const Derivation& d) {
  std::string tex = fmt::format(
      "\\subsection{{Derived from the Lagrangian: preset \\texttt{{{}}}, {} ground}}\n",
      ToString(d.preset), ToString(d.surface));
  tex += "{\\parskip=3pt\n";
  for (const DerivedEquation& e : d.equations) {
    if (e.name == "alpha_ddot" || e.name == "beta_ddot") continue;  // long; in the JSON
    tex += BrokenMath(fmt::format("\\texttt{{{}}}: ", TexText(e.name)), e.latex, true) + "\n";
  }
  tex += "}\n";
  int passed = 0;
  for (const SymbolicCheck& c : d.checks) passed += c.passed ? 1 : 0;
  tex += fmt::format("{} of {} checks hold:\n{{\\small\\begin{{longtable}}{{>{{\\raggedright}}p{{0.7\\textwidth}}l>{{\\raggedright\\arraybackslash}}p{{0.15\\textwidth}}}}\\toprule\n"
                     "check & result & difference\\\\\\midrule\\endhead\n",
                     passed, d.checks.size());
  for (const SymbolicCheck& c : d.checks) {
    // A long difference (of a failed proof) is in the JSON; the table says that it is not zero.
    const std::string difference = c.difference.size() > 40 ? "\\neq 0" : c.difference_latex;
    tex += fmt::format("{} & {} & ${}$\\tabularnewline\n",
                       c.name_latex.empty() ? TexText(c.name) : c.name_latex,
                       c.passed ? "proved" : "\\textbf{fails}", difference);
  }
  tex += "\\bottomrule\\end{longtable}}\n";
  return tex;
}

std::string PaperChecksLatex(const std::vector<PaperVerdict>& verdicts) {
  std::string tex =
      "{\\small\\begin{longtable}{>{\\raggedright}p{0.33\\textwidth}l>{\\raggedright\\arraybackslash}p{0.45\\textwidth}}\\toprule\n"
      "equation (ERRATA row) & verdict & what the derivation says\\\\\\midrule\\endhead\n";
  for (const PaperVerdict& v : verdicts) {
    std::string said = v.fix_latex;
    if (said.empty() && v.verdict != Verdict::kAgrees) {
      // A long difference is in the JSON of wip derive --check-paper.
      said = v.difference.size() > 170 ? "differs (the difference is in the JSON)"
                                       : "differs by $" + v.difference_latex + "$";
    }
    if (v.verdict != Verdict::kAgrees && v.agrees_with_paper_model && v.reference == "physics") {
      said += " (holds in the paper's own model)";
    }
    if (v.verdict == Verdict::kAgrees && !v.agrees_with_physics && v.reference == "paper") {
      said += said.empty() ? "holds in the paper's model; physically not (rows 7, 19)"
                           : "; physically not (rows 7, 19)";
    }
    const std::string label = v.label_latex.empty() ? Breakable(v.label) : v.label_latex;
    const std::string part = v.part_latex.empty() ? Breakable(v.part) : v.part_latex;
    tex += fmt::format("{}{} ({}) & \\texttt{{{}}} & {}\\tabularnewline*\n", label,
                       v.part.empty() ? "" : " (" + part + ")", TexText(v.errata),
                       TexText(std::string(ToString(v.verdict))), said);
    tex += "\\multicolumn{3}{>{\\raggedright\\arraybackslash}p{0.95\\textwidth}}{" +
           BrokenMath("\\quad printed: ", v.printed_latex, false) + "}\\tabularnewline[3pt]\n";
  }
  tex += "\\bottomrule\\caption{The paper's displayed equations, entered as printed "
         "(\\texttt{lib/data/paper\\_equations.toml}) and checked by \\texttt{wip derive --check-paper} "
         "against the derivation from the Lagrangian: \\emph{physics} is section 2's Lagrangian "
         "with one motor torque, \\emph{paper's model} the paper's own torque and gravity terms.}"
         "\\end{longtable}}\n";
  return tex;
}

std::string DerivationDocument(const std::vector<Derivation>& derivations,
                               const std::vector<PaperVerdict>* paper) {
  std::string tex = "\\documentclass[10pt]{article}\n\\usepackage[margin=2cm]{geometry}\n" +
                    CommonPreamble() +
                    "\\usepackage{amsmath,amssymb,array,booktabs,longtable,graphicx}\n"
                    "\\begin{document}\n\\section*{wip derive}\n";
  for (const Derivation& d : derivations) tex += DerivationLatex(d);
  if (paper != nullptr) tex += "\\subsection*{The paper as printed}\n" + PaperChecksLatex(*paper);
  tex += "\\end{document}\n";
  return tex;
}

}  // namespace wip
