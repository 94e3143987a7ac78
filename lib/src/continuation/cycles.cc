// The periodic orbits born at a Hopf point of the PID (or PD) flow, continued by shooting
// (continuation.h, issue 15 item 4a).
#include "continuation_internal.h"
#include "wip/error.h"

namespace wip::detail {

Branch CycleBranch(const Model&, const Gains&, const ContinuationOptions&) {
  throw invalid_argument("start", "start = cycle: in progress");
}

}  // namespace wip::detail
