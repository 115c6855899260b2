// The dynamic plant (docs/dynamics.md): a rigid body on four mecanum wheels with inertia, regularised Coulomb
// slip across the rollers, rolling resistance along them, and per wheel a sampled PI velocity loop whose torque
// is clipped by the motor's torque-speed line. Selected by `plant: {type: dynamic}`; the kinematic plant
// (plant.hpp) stays the default.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

enum class PlantType { kinematic, dynamic };
inline constexpr EnumName<PlantType> kPlantTypeNames[] = {{"kinematic", PlantType::kinematic}, {"dynamic", PlantType::dynamic}};
inline constexpr const char* to_string(PlantType v) { return name_of(kPlantTypeNames, v); }

// The motor of one wheel, at the wheel (after the gearbox).
struct MotorSpec {
  double stall_torque_Nm{limits::kDefaultStallTorque_Nm};   // tau_stall [N m]
  double free_speed_rad_s{limits::kDefaultFreeSpeed_rad_s};  // omega_free [rad/s]
  double max_torque_Nm{limits::kDefaultStallTorque_Nm};     // tau_max, a current limit [N m]
  double kp_Nms{limits::kDefaultMotorKp_Nms};               // PI proportional gain [N m s/rad]
  double ki_Nm{limits::kDefaultMotorKi_Nm};                 // PI integral gain [N m/rad]
  std::optional<double> period_s;  // the loop's period [s]; absent: the largest dt / n <= kDefaultMotorPeriod_s
};

// The `plant` section as given; every number a default when absent.
struct PlantSpec {
  PlantType type{PlantType::kinematic};
  double mass_kg{limits::kDefaultMass_kg};                       // m [kg]
  double yaw_inertia_kgm2{limits::kDefaultYawInertia_kgm2};      // I_z about the centre of mass [kg m^2]
  Vec2 com_offset_m{Vec2::Zero()};                               // c = (c_x, c_y), from the wheels' centre [m]
  double wheel_inertia_kgm2{limits::kDefaultWheelInertia_kgm2};  // J_w, wheel and reflected rotor [kg m^2]
  double wheel_damping_Nms{limits::kDefaultWheelDamping_Nms};    // b_w [N m s/rad]
  double friction{limits::kDefaultFriction};                     // mu [-]
  double slip_velocity_m_s{limits::kDefaultSlipVelocity_m_s};    // v_s [m/s]
  double rolling_resistance{limits::kDefaultRollingResistance};  // c_rr [-]
  // The wheels' true radius a [m]; absent: robot.wheel_radius, the radius the controller's model (W, B) assumes.
  std::optional<double> wheel_radius_m;
  MotorSpec motor;
  int substeps{1};  // plant steps per motor period
};

// The validated plant, with everything the step needs derived once (make_dynamic_plant in model.cpp).
struct DynamicPlant {
  std::array<Vec2, kWheels> p;   // contact points (x_i, y_i) [m]
  std::array<Vec3, kWheels> q;   // V_i^T n_i: d sigma_i / d nu, and the generalised direction of f_i [m/m, m/m, m]
  std::array<Vec3, kWheels> w;   // V_i^T e_i: d rho_i / d nu, and that of the roller force [-, -, m]
  Vec4 a_c{Vec4::Zero()};        // a cos(gamma_i): wheel speed to drive speed across the roller [m]
  Vec4 N{Vec4::Zero()};          // static normal loads [N]
  Mat3 M{Mat3::Identity()};      // generalised mass about the wheels' centre [kg, kg m, kg m^2]
  double m{0}, cx{0}, cy{0};     // mass [kg] and centre-of-mass offset [m]
  double Jw{0}, bw{0}, mu{0}, vs{0}, crr{0};
  double tau_stall{0}, w_free{0}, tau_max{0}, kp{0}, ki{0};
  double period_s{0};            // the motor loop's period T [s]
  int motor_steps{1};            // motor periods per control step: dt = motor_steps T
  int substeps{1};               // plant steps per motor period: h = T / substeps
};

// The plant's own state (State::dyn).
struct DynamicState {
  Twist nu;                         // body twist (u, v, r) at the wheels' centre [m/s, m/s, rad/s]
  Vec4 omega{Vec4::Zero()};         // wheel speeds [rad/s]
  Vec4 integral{Vec4::Zero()};      // the PI integrators, int (omega_c - omega) dt [rad]
  Vec4 tau_request{Vec4::Zero()};   // the PI output held over the motor period [N m]
};

// What the plant did over one control step, for the outputs.
struct DynamicStep {
  Vec4 omega_mean{Vec4::Zero()};  // mean wheel speed over the step [rad/s] (the encoders' angle change / dt)
  Twist nu_mean;                  // mean body twist over the step [m/s, m/s, rad/s]
  Vec4 tau{Vec4::Zero()};         // delivered torque at the end of the step [N m]
  Vec4 tau_start{Vec4::Zero()};   // and at its start, t_k [N m]
  Vec4 slip{Vec4::Zero()};        // slip across the roller sigma_i at the end of the step [m/s]
  Vec4 energy_J{Vec4::Zero()};    // int tau omega dt over the step, per wheel [J]
  Vec4 tau_motor_mean{Vec4::Zero()};    // mean motor torque over the step, also against a lock (the current) [N m]
  Vec4 tau_request_mean{Vec4::Zero()};  // mean PI request over the step's motor periods [N m]
  unsigned request_clipped{0};    // bit w: wheel w's request met the torque-speed line or tau_max in the step
  unsigned torque_limited{0};     // bit w: wheel w's request was clipped at a motor sample of the step
  std::int64_t newton_iterations{0};  // over the step's plant steps
  std::int64_t unconverged{0};        // plant steps that stopped at kMaxNewtonIterations
};

// Per-run figures of the dynamic plant, accumulated over the steps.
struct DynamicStats {
  Vec4 slip_rms_m_s{Vec4::Zero()};           // RMS slip across the roller, at the end of each step [m/s]
  Vec4 peak_torque_Nm{Vec4::Zero()};         // peak |delivered torque| [N m]
  Vec4 torque_limited_time_s{Vec4::Zero()};  // time with the request clipped at a motor sample [s]
  Vec4 slipping_time_s{Vec4::Zero()};        // time with |slip| > kSlippingSpeed_m_s [s]
  Vec4 energy_J{Vec4::Zero()};               // int tau omega dt [J]
  double newton_mean_iterations{0};          // per plant step
  std::int64_t unconverged_steps{0};         // plant steps whose Newton iteration stopped at its limit
};
struct DynamicAccumulator {
  Vec4 slip_sq{Vec4::Zero()}, peak_tau{Vec4::Zero()}, energy{Vec4::Zero()};
  Vec4 limited_steps{Vec4::Zero()}, slipping_steps{Vec4::Zero()};
  std::int64_t n{0};  // steps added
  std::int64_t newton{0}, unconverged{0}, plant_steps{0};
  void add(const DynamicStep& d, int plant_steps_per_step) {
    ++n;
    newton += d.newton_iterations;
    unconverged += d.unconverged;
    plant_steps += plant_steps_per_step;
    slip_sq += d.slip.cwiseAbs2();
    peak_tau = peak_tau.cwiseMax(d.tau.cwiseAbs());
    energy += d.energy_J;
    for (int w = 0; w < kWheels; ++w) {
      limited_steps(w) += (d.torque_limited >> w) & 1u;
      slipping_steps(w) += std::abs(d.slip(w)) > limits::kSlippingSpeed_m_s;
    }
  }
  DynamicStats stats(double dt_s) const {
    DynamicStats s;
    if (n > 0) s.slip_rms_m_s = (slip_sq / static_cast<double>(n)).cwiseSqrt();
    s.peak_torque_Nm = peak_tau;
    s.torque_limited_time_s = limited_steps * dt_s;
    s.slipping_time_s = slipping_steps * dt_s;
    s.energy_J = energy;
    s.newton_mean_iterations = plant_steps > 0 ? static_cast<double>(newton) / static_cast<double>(plant_steps) : 0.0;
    s.unconverged_steps = unconverged;
    return s;
  }
};

// Contact and wheel forces at one state (exposed for the tests and the energy check).
struct ContactForces {
  Vec4 sigma{Vec4::Zero()};  // slip across the rollers [m/s]
  Vec4 rho{Vec4::Zero()};    // rolling speed along the rollers [m/s]
  Vec4 f{Vec4::Zero()};      // slip force along n_i [N]
  Vec4 g{Vec4::Zero()};      // roller rolling-resistance force along e_i [N]
  Vec3 Q{Vec3::Zero()};      // generalised force on the body [N, N, N m]
};
ContactForces contact_forces(const DynamicPlant& P, const Twist& nu, const Vec4& omega);

// Delivered torque for a request at wheel speed omega: the torque-speed line, then tau_max [N m].
inline double torque_limit(const DynamicPlant& P, double tau_request, double omega) {
  const double line = P.tau_stall * (1.0 - omega * std::copysign(1.0, tau_request) / P.w_free);
  const double lim = std::max(0.0, std::min(P.tau_max, line));
  return std::clamp(tau_request, -lim, lim);
}

// Kinetic energy of body and wheels [J].
double kinetic_energy(const DynamicPlant& P, const DynamicState& x);

// One plant step of h_s with the delivered torques tau held: implicit Euler in (nu, omega) by Newton's method, then
// the pose with the new twist. held: bit w means wheel w's speed is prescribed (a locked or stuck wheel), omega(w)
// kept. Returns the Newton iterations taken (kMaxNewtonIterations: stopped there, not converged).
int plant_substep(const DynamicPlant& P, double h_s, const Vec4& tau, unsigned held, DynamicState& x, Pose& eta);

// One control step: motor_steps periods of the PI loop on the command omega_c, each with substeps plant steps.
// torque_gain is the delivered fraction of each motor's torque (the true health lambda of a weak or free-rolling
// wheel); held wheels turn at held_speed; off: bit w switches wheel w's motor off (a wheel the allocation removed).
DynamicStep advance_dynamic(const DynamicPlant& P, const Vec4& omega_c, const Vec4& torque_gain, unsigned held,
                            const Vec4& held_speed, unsigned off, DynamicState& x, Pose& eta);

}  // namespace ftcsim
