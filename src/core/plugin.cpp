#include "ftcsim/core/plugin.hpp"

#include <cmath>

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

}  // namespace detail

Model use_plugins(Model model, AllocatorPlugin* allocator) {
  if (!allocator) return model;
  if (model.stages.linear_map && model.stages.hold == Hold::continuous && model.integrator == Integrator::rk4)
    throw ScenarioError(FieldId::controller_hold,
                        "a plug-in stage is called once a step, but RK4 with a continuous hold evaluates the "
                        "allocation inside the step",
                        "continuous", "zero_order, or the euler integrator");
  model.allocator_plugin = allocator;
  model.stages.linear_map = false;  // the general variant: allocate, actuate, plant
  model.stages.hold = Hold::zero_order;
  return model;
}

}  // namespace ftcsim
