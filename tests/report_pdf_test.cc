// Builds the PDF of a small study where TeX Live is installed (labelled slow: about 20 s).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "test_utilities/matchers.h"
#include "wip/report.h"
#include "wip/study.h"
#include "wip/symbolic.h"

namespace wip {
namespace {

TEST(ReportPdf, BuildsWithoutLatexErrorsWhereTexLiveIsInstalled) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("wip_report_pdf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Study s = PaperStudy();
  s.presets = {Preset::kPaper, Preset::kPhysicalL};
  s.map_points = 21;
  s.tuning_evaluations = 60;
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = true;
  const ReportSummary r = WriteReport(s, o);
  EXPECT_TRUE(r.pdf_built) << r.pdf_message;
  EXPECT_TRUE(fs::exists(dir / "report.pdf"));
  EXPECT_GT(fs::file_size(dir / "report.pdf"), 50000u);
  // No build directory or log is left behind.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().filename().string().rfind(".latex", 0), 0u) << e.path();
  }
  EXPECT_FALSE(fs::exists(dir / "report.latex.log"));
  fs::remove_all(dir);
}

TEST(DerivationPdf, DeriveLatexDocumentBuildsWithPdflatex) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("wip_derive_pdf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<Derivation> derivations;
  for (SymbolicSurface surface : {SymbolicSurface::kFlat, SymbolicSurface::kCurve}) {
    DeriveOptions o;
    o.preset = Preset::kPhysical;
    o.surface = surface;
    o.random_states = 10;
    derivations.push_back(Derive(o));
  }
  const std::vector<PaperVerdict> paper = CheckPaper();
  std::ofstream(dir / "derive.tex") << DerivationDocument(derivations, &paper);
  const std::string command = "cd " + dir.string() +
                              " && pdflatex -interaction=nonstopmode -halt-on-error derive.tex "
                              ">/dev/null 2>&1 && pdflatex -interaction=nonstopmode -halt-on-error "
                              "derive.tex >/dev/null 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << "see " << (dir / "derive.log");
  EXPECT_TRUE(fs::exists(dir / "derive.pdf"));
  if (fs::exists(dir / "derive.pdf")) fs::remove_all(dir);
}

}  // namespace
}  // namespace wip
