// libFuzzer target: any text given to the study and robot parsers is either accepted or refused
// with wip::invalid_argument whose one-line message starts "FILE:" and names the allowed form.
// Any other exception, a crash, a hang or a sanitizer report is a finding. Run by scripts/fuzz.sh.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "wip/error.h"
#include "wip/robot_file.h"
#include "wip/study.h"

namespace {

void ExpectContract(const wip::invalid_argument& e, const char* parser) {
  const std::string what = e.what();
  const bool names_file = what.rfind("fuzz.toml", 0) == 0;
  const bool has_range = what.find("allowed") != std::string::npos;
  const bool one_line = what.find('\n') == std::string::npos;
  if (!names_file || !has_range || !one_line) {
    std::fprintf(stderr, "%s broke the message contract: %s\n", parser, what.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wip::ParseStudy(text, "fuzz.toml");
  } catch (const wip::invalid_argument& e) {
    ExpectContract(e, "ParseStudy");
  }
  try {
    (void)wip::ParseRobot(text, "fuzz.toml");
  } catch (const wip::invalid_argument& e) {
    ExpectContract(e, "ParseRobot");
  }
  return 0;
}
