#include "wip/si.h"

namespace wip {

SiUnits::SiUnits(const PhysicalRobot& robot, Preset preset)
    : robot_(robot), preset_(preset), time_scale_(0.0), torque_unit_(0.0) {
  robot_.Validate();
  time_scale_ = robot_.TimeScale();                          // t = tau sqrt(l/g)
  torque_unit_ = robot_.TorqueUnit(TorqueScaleOf(preset));  // mu = 2 M r g h or 2 M l g h
}

SiGains SiUnits::ToSi(const Gains& g) const {
  return {Kp(g.k1), Kd(g.k2), Ki(g.k3), Torque(g.h0)};
}

Gains SiUnits::FromSi(const SiGains& g) const {
  Gains out;
  out.k1 = K1(g.kp);
  out.k2 = K2(g.kd);
  out.k3 = K3(g.ki);
  out.h0 = DimensionlessTorque(g.mu0);
  return out;
}

}  // namespace wip
