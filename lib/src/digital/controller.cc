// The digital loop's names, and the open loop linearised in the state and in
// the torque (digital.h).
#include <cmath>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "wip/digital.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/linearize.h"

namespace wip {

std::string_view ToString(JurySingularity s) { return NameIn(kJurySingularityNames, s); }
std::string_view ToString(StabilityLoss c) { return NameIn(kStabilityLossNames, c); }

LinearPlant LinearisePlant(const Model& model, const Controller& controller) {
  // The digital loop with a motor needs beta' as a third state: not built (issue 27 item 4).
  RequireIdealTorque(controller, "the digital loop's linearisation");
  if (!model.is_straight() || model.is_soft()) {
    throw invalid_choice("surface", "the digital loop is linearised on a straight rigid path: "
                                    "allowed " + FieldMention("surface") + " flat or incline");
  }
  const Linearization l = Linearize(model, controller);
  if (!l.found) throw invalid_argument("k1", "no equilibrium to linearise about: " + l.message);
  LinearPlant plant;
  plant.alpha = l.alpha;
  plant.A = l.A;
  const Gains& g = controller.gains;
  plant.torque = g.h0 + g.k1 * l.alpha + g.k3 * l.A;
  // The open loop: no feedback, the torque a constant input h0 = u carried as the third variable.
  using Jet = ceres::Jet<double, 3>;
  BasicFlow<Jet> f = FlowCast<Jet>(Flow::Of(model, ControllerWith(Gains{0.0, 0.0, 0.0, 0.0})));
  f.h0 = Jet(plant.torque, 2);
  const Jet alpha_ddot = ReducedAlphaDdot(f, Jet(plant.alpha, 0), Jet(0.0, 1), Jet(0.0));
  plant.a21 = alpha_ddot.v[0];
  plant.a22 = alpha_ddot.v[1];
  plant.b = alpha_ddot.v[2];
  return plant;
}

}  // namespace wip
