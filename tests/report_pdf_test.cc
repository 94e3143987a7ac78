// Builds the PDFs where TeX Live is installed (labelled slow: about two minutes): the default
// report, twice under SOURCE_DATE_EPOCH, and the document of `wip derive --all --latex`. Both must
// be typeset cleanly (no "Overfull \hbox", no undefined reference), and the report's PDF must be
// byte-identical across builds (issue 11 items 3 and 4).
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "test_utilities/matchers.h"
#include "wip/report.h"
#include "wip/study.h"
#include "wip/symbolic.h"

namespace wip {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Sets an environment variable for the scope, restoring what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(ReportPdf, DefaultReportHasNoOverfullBoxAndIsByteIdenticalUnderSourceDateEpoch) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  const ScopedEnv epoch("SOURCE_DATE_EPOCH", "1700000000");
  std::string pdf[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path dir = fs::temp_directory_path() /
                         fmt::format("wip_report_pdf_{}_{}", static_cast<long>(::getpid()), run);
    fs::remove_all(dir);
    ReportOptions o;
    o.out_dir = dir.string();
    o.pdf = true;
    const ReportSummary r = WriteReport(PaperStudy(), o);
    ASSERT_EQ(r.pdf, PdfStatus::kBuilt) << ToString(r.pdf) << ": " << r.pdf_message;
    EXPECT_EQ(r.overfull_boxes, 0) << "pdflatex reports Overfull \\hbox in report.tex";
    EXPECT_EQ(r.undefined_references, 0);
    EXPECT_GT(fs::file_size(dir / "report.pdf"), 50000u);
    // No build directory or log is left behind.
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_NE(e.path().filename().string().rfind(".latex", 0), 0u) << e.path();
    }
    EXPECT_FALSE(fs::exists(dir / "report.latex.log"));
    pdf[run] = ReadBytes(dir / "report.pdf");
    fs::remove_all(dir);
  }
  EXPECT_TRUE(pdf[0] == pdf[1]) << "two PDF builds under SOURCE_DATE_EPOCH differ";
}

// A robot study's report typesets cleanly too: a robot whose gains are tuned, with a soft floor,
// and one whose [controller] does not stabilise it (no basin; a map unstable throughout).
TEST(ReportPdf, RobotReportsHaveNoOverfullBox) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  const std::string robot =
      "[robot]\npendulum_mass = 2.0\nwheel_mass = 0.2\nwheel_radius = 0.05\npendulum_length = 0.25\n"
      "torque_limit = 1.5\nwheel_speed_limit = 40\n[pid]\nmap_points = 21\n[soft]\ntau = 1000\n";
  const std::pair<const char*, std::string> studies[] = {
      {"tuned", robot + "nu_N_m = 0.01\n[tuning]\nevaluations = 60\n"},
      {"unstable", robot + "[controller]\nkp = 0.5\nkd = 0.01\n"}};
  for (const auto& [name, toml] : studies) {
    const fs::path dir = fs::temp_directory_path() /
                         fmt::format("wip_report_pdf_{}_{}", static_cast<long>(::getpid()), name);
    fs::remove_all(dir);
    ReportOptions o;
    o.out_dir = dir.string();
    o.pdf = true;
    const ReportSummary r = WriteReport(ParseStudy(toml, std::string(name) + ".toml"), o);
    ASSERT_EQ(r.pdf, PdfStatus::kBuilt) << name << ": " << ToString(r.pdf) << ": " << r.pdf_message;
    EXPECT_EQ(r.overfull_boxes, 0) << name;
    EXPECT_EQ(r.undefined_references, 0) << name;
    fs::remove_all(dir);
  }
}

// A tiny study (a robot its gains do not stabilise: no basin, no floor, an 11-point map) titled
// with what the fuzz campaign of issue 30 found: \input{/etc/hostname} read that file into the
// PDF, \loop\iftrue\repeat hung pdflatex, TeX's specials and an unbalanced brace made it fail.
Study HostileTitleStudy() {
  return ParseStudy(
      R"(title = "\\input{/etc/hostname} \\loop\\iftrue\\repeat {open % & # $ _ } ~ ^ \\ M\u00fcller \u20ac")"
      "\n[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
      "gravity = 10\n[pid]\nmap_points = 11\n[soft]\ntau = 400\n[controller]\nk1 = 2\nk2 = 0.5\n",
      "tiny {study} 100% #1.toml");
}

// Builds the tiny study's PDF into a fresh directory and returns its bytes ("" on failure).
std::string TinyPdf(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       fmt::format("wip_report_pdf_{}_{}", static_cast<long>(::getpid()), name);
  fs::remove_all(dir);
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = true;
  o.pdflatex_seconds = 300;  // a guard against a hang: far above the few seconds it takes
  const ReportSummary r = WriteReport(HostileTitleStudy(), o);
  EXPECT_EQ(r.pdf, PdfStatus::kBuilt) << ToString(r.pdf) << ": " << r.pdf_message;
  const std::string pdf = ReadBytes(dir / "report.pdf");
  fs::remove_all(dir);
  return pdf;
}

// Issue 30: the title is set as text, and the PDF builds.
TEST(ReportPdf, AHostileTitleIsTypesetAsTextAndThePdfBuilds) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  EXPECT_GT(TinyPdf("hostile").size(), 10000u);
}

// Issue 30: report.pdf differed between two runs unless the user set SOURCE_DATE_EPOCH (its
// creation date was the clock's). Without it the PDF has a fixed date: the same bytes twice.
TEST(ReportPdf, TwoBuildsAreByteIdenticalWithoutSourceDateEpoch) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  const char* old = std::getenv("SOURCE_DATE_EPOCH");
  const std::optional<std::string> kept = old ? std::optional<std::string>(old) : std::nullopt;
  ::unsetenv("SOURCE_DATE_EPOCH");
  const std::string first = TinyPdf("first");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // the clock's date would differ
  const std::string second = TinyPdf("second");
  if (kept) ::setenv("SOURCE_DATE_EPOCH", kept->c_str(), 1);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(first == second) << "two PDF builds without SOURCE_DATE_EPOCH differ";
}

TEST(DerivationPdf, DeriveAllLatexDocumentHasNoOverfullBox) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("wip_derive_pdf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // What `wip derive --all --check-paper --latex` writes (fewer random states: the same LaTeX).
  std::vector<Derivation> derivations;
  for (Preset preset : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    for (SurfaceKind surface : {SurfaceKind::kFlat, SurfaceKind::kIncline,
                                SurfaceKind::kSoft, SurfaceKind::kCurve}) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = 10;
      derivations.push_back(Derive(o));
    }
  }
  const std::vector<PaperVerdict> paper = CheckPaper();
  std::ofstream(dir / "derive.tex") << DerivationDocument(derivations, &paper);
  ASSERT_EQ(RunPdflatex(dir, "derive"), PdfStatus::kBuilt) << "see " << (dir / "latex.log");
  EXPECT_TRUE(fs::exists(dir / "derive.pdf"));
  const LatexLog log = ReadLatexLog(dir / "derive.log");
  EXPECT_EQ(log.overfull_boxes, 0) << "see " << (dir / "derive.log");
  EXPECT_EQ(log.undefined_references, 0) << "see " << (dir / "derive.log");
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace wip
