// The soft ground's stick-slip cycle as a fixed point of its event-to-event return map, continued
// in one parameter (continuation.h, issue 15 item 4b).
#include "continuation_internal.h"
#include "wip/error.h"

namespace wip::detail {

Branch StickSlipBranch(const Model&, const Gains&, const ContinuationOptions&) {
  throw invalid_argument("start", "start = stick-slip: in progress");
}

}  // namespace wip::detail
