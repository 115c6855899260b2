#include "ftcsim/core/plugin.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "ftcsim/core/model.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

StageError::StageError(std::string stage, std::int64_t k, double t_s, const std::string& what)
    : std::runtime_error("the " + stage + " plug-in stopped the run at step " + std::to_string(k) + " (t = " +
                         format_number(t_s) + " s): " + what),
      stage_(std::move(stage)), k_(k), t_s_(t_s) {}

Vec4 AllocatorCall::builtin() const { return allocate(problem, xi_c, state); }

namespace detail {

Vec4 plugged_allocate(const Model& model, const Reconfiguration& rc, const Twist& xi_c, std::int64_t k, double t,
                      const Pose& eta_c, AllocatorState& st) {
  const AllocatorCall call{k, t, xi_c, rc.alloc.BH, rc.Hhat, rc.alloc.qdot_max, eta_c, rc.alloc, st};
  const Vec4 qdot = model.allocator_plugin->allocate(call);
  for (int w = 0; w < kWheels; ++w)
    if (!std::isfinite(qdot(w)))
      throw StageError("allocator", k, t,
                       "wheel " + std::to_string(w + 1) + " speed is " + format_number(qdot(w)) +
                           " (expected a finite number [rad/s])");
  return qdot;
}

Twist plugged_control(const Model& model, const Reconfiguration& rc, std::int64_t k, double t, const Pose& eta_c,
                      const Reference& r, double psi_c, const Twist& xi_c_builtin) {
  const ControllerCall call{k, t, eta_c, r.eta_d, r.eta_d_dot, psi_c, rc.Hhat, rc.alloc.BH, xi_c_builtin};
  const Twist xi_c = model.controller_plugin->control(call);
  static constexpr const char* kAxes[] = {"u [m/s]", "v [m/s]", "r [rad/s]"};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(xi_c(i)))
      throw StageError("controller", k, t,
                       std::string("twist ") + kAxes[i] + " is " + format_number(xi_c(i)) + " (expected a finite number)");
  return xi_c;
}

unsigned plugged_estimate(const Model& model, std::int64_t k, State& st) {
  const double t = static_cast<double>(k) * model.dt_s;
  const Vec4 tau = model.stages.current_sensor ? st.tau_meas : Vec4::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec4 lambda_hat;
  for (int w = 0; w < kWheels; ++w) lambda_hat(w) = st.fdi.wheel[static_cast<std::size_t>(w)].lambda_hat;
  const EstimatorCall call{k, t, model.dt_s, st.m, st.omega_meas, tau, model.kin.B, st.plugin_Hhat, st.fdi.Hhat, lambda_hat};
  const Vec4 Hhat = model.estimator_plugin->estimate(call);
  unsigned fell = 0;
  for (int w = 0; w < kWheels; ++w) {
    if (!(Hhat(w) >= 0.0 && Hhat(w) <= 1.0))
      throw StageError("estimator", k, t,
                       "wheel " + std::to_string(w + 1) + " health is " + format_number(Hhat(w)) + " (expected 0..1)");
    if (Hhat(w) < st.plugin_Hhat(w)) fell |= 1u << w;
  }
  st.plugin_Hhat = Hhat;
  return fell;
}

}  // namespace detail

Model use_plugins(Model model, const Plugins& plugins) {
  if (!plugins.allocator && !plugins.controller && !plugins.estimator) return model;
  if (model.stages.linear_map && model.stages.hold == Hold::continuous && model.integrator == Integrator::rk4)
    throw ScenarioError(FieldId::controller_hold,
                        "a plug-in stage is called once a step, but RK4 with a continuous hold evaluates the "
                        "law inside the step",
                        "continuous", "zero_order, or the euler integrator");
  if (plugins.estimator && !model.stages.estimator)
    throw ScenarioError(FieldId::controller_health, "an estimator plug-in gives the known health, so the health must be estimated",
                        to_string(model.health_mode), "estimated");
  model.allocator_plugin = plugins.allocator;
  model.controller_plugin = plugins.controller;
  model.estimator_plugin = plugins.estimator;
  model.stages.linear_map = false;  // the general variant: allocate, actuate, plant
  model.stages.hold = Hold::zero_order;
  return model;
}

}  // namespace ftcsim
