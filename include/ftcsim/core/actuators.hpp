// The actuators: per wheel, the command qdot goes through a first-order motor lag, an acceleration
// limit and a speed clip; the wheel then delivers omega = lambda m (docs/model.md, "Actuators").
#pragma once
#include <algorithm>
#include <cmath>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/scalar_lane.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

// Validated motor parameters, fixed for the run.
struct ActuatorModel {
  Vec4 max_speed_rad_s{Vec4::Constant(kUnlimited)};   // omega_max per wheel [rad/s]
  Vec4 max_accel_rad_s2{Vec4::Constant(kUnlimited)};  // |m'| limit per wheel [rad/s^2]
  Vec4 time_constant_s{Vec4::Zero()};                 // tau per wheel [s]; 0 = no lag
  Vec4 lag_gain{Vec4::Ones()};                        // 1 - exp(-dt/tau), the exact step of the lag [-]
  bool speed_limited{false};
  bool accel_limited{false};
  bool lagged{false};
  bool ideal() const { return !speed_limited && !accel_limited && !lagged; }
};

// What the actuators did in one step; bit w is wheel w.
struct ActuatorFlags {
  unsigned saturated{0};     // |m| at omega_max (within kSaturationRelTol)
  unsigned rate_limited{0};  // the acceleration limit acted
};

// Advances the motor speeds m [rad/s] over one step of dt_s under the command qdot [rad/s] held over the step,
// and returns the delivered wheel speeds omega = lambda m [rad/s].
inline Vec4 actuate(const ActuatorModel& a, double dt_s, const Vec4& qdot, const Vec4& lambda, Vec4& m,
                    ActuatorFlags& flags) {
  flags = {};
  Vec4 omega;
  for (int w = 0; w < kWheels; ++w) {
    bool rate = false, sat = false;
    lanes::actuate_wheel<lanes::ScalarLane>(qdot(w), m(w), a.lagged, a.lag_gain(w), a.accel_limited,
                                            a.max_accel_rad_s2(w) * dt_s, a.speed_limited, a.max_speed_rad_s(w),
                                            1.0 - limits::kSaturationRelTol, rate, sat);
    if (rate) flags.rate_limited |= 1u << w;
    if (sat) flags.saturated |= 1u << w;
    omega(w) = lambda(w) * m(w);
  }
  return omega;
}

}  // namespace ftcsim
