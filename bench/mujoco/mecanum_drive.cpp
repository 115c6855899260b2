// Drives a roller-level MuJoCo model of the mecanum base (bench/mujoco/compare.py writes it) with the wheel
// commands of an ftcsim time series, through the same 1 kHz PI loops and torque-speed clip as ftcsim's dynamic
// plant (docs/dynamics.md, "Motor"), and writes the base's pose at every control step. A comparison tool, not
// part of the build: scripts/mujoco-compare.sh compiles it against Debian's libmujoco-dev.
// Usage: mecanum_drive MODEL.xml TIMESERIES.csv OUT.csv FAULT WHEEL ONSET_S
//        (FAULT: none | locked | free_rolling; WHEEL 0..3; the motor constants are the defaults of docs/dynamics.md)
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {
constexpr double kStall = 2.38, kFree = 32.7, kMax = 2.38, kKp = 0.5, kKi = 10.0, kPeriod = 1e-3;  // [N m], [rad/s], [N m], ...
constexpr double kSettle_s = 0.5;  // the base settles on its rollers before t = 0, wheels held at 0 rad/s
// A locked wheel: joint damping, implicit in MuJoCo's Euler; under the 0.9 N m a contact can take it creeps at
// 0.009 rad/s (stiffer made the step unstable at 1e-4 s).
constexpr double kLockDamping_Nms = 100.0;
const char* kWheels[4] = {"front_left", "rear_left", "rear_right", "front_right"};

double clip(double request, double omega) {
  const double line = kStall * (1.0 - omega * std::copysign(1.0, request) / kFree);
  const double lim = std::max(0.0, std::min(kMax, line));
  return std::clamp(request, -lim, lim);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: mecanum_drive MODEL.xml TIMESERIES.csv OUT.csv none|locked|free_rolling WHEEL ONSET_S\n");
    return 2;
  }
  const std::string fault = argv[4];
  const int fault_wheel = std::atoi(argv[5]);
  const double onset_s = std::atof(argv[6]);
  char err[1000] = "";
  mjModel* m = mj_loadXML(argv[1], nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "error: %s\n", err);
    return 2;
  }
  mjData* d = mj_makeData(m);
  // The commands: t_s and qdot_I_NAME_rad_s of the ftcsim time series, held over each step.
  std::ifstream in(argv[2]);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  std::vector<int> qcol(4, -1);
  int tcol = -1;
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "t_s") tcol = static_cast<int>(i);
    for (int w = 0; w < 4; ++w)
      if (head[i] == "qdot_" + std::to_string(w + 1) + "_" + kWheels[w] + "_rad_s") qcol[w] = static_cast<int>(i);
  }
  std::vector<double> t;
  std::vector<std::array<double, 4>> qdot;
  while (std::getline(in, line)) {
    const auto f = split(line);
    t.push_back(std::atof(f[tcol].c_str()));
    std::array<double, 4> q{};
    for (int w = 0; w < 4; ++w) q[w] = std::atof(f[qcol[w]].c_str());
    qdot.push_back(q);
  }
  int dof[4], act[4];
  for (int w = 0; w < 4; ++w) {
    const int j = mj_name2id(m, mjOBJ_JOINT, (std::string("wheel_") + kWheels[w]).c_str());
    dof[w] = m->jnt_dofadr[j];
    act[w] = mj_name2id(m, mjOBJ_ACTUATOR, (std::string("motor_") + kWheels[w]).c_str());
  }
  const int sub = static_cast<int>(std::lround(kPeriod / m->opt.timestep));
  double integral[4] = {0, 0, 0, 0}, request[4] = {0, 0, 0, 0};
  const auto motor_period = [&](const std::array<double, 4>& cmd, bool faulty) {
    for (int w = 0; w < 4; ++w) {
      const double omega = d->qvel[dof[w]];
      const double e = cmd[w] - omega;
      request[w] = kKp * e + kKi * integral[w];
      const bool clipped = clip(request[w], omega) != request[w];
      if (!clipped || e * request[w] < 0.0) integral[w] += e * kPeriod;
    }
    for (int s = 0; s < sub; ++s) {
      for (int w = 0; w < 4; ++w) {
        const bool off = faulty && w == fault_wheel && fault != "none";
        d->ctrl[act[w]] = off ? 0.0 : clip(request[w], d->qvel[dof[w]]);
      }
      mj_step(m, d);
    }
  };
  // Settle, then start the clock at the pose reached (x, y, psi are compared relative to it).
  for (int k = 0; k < static_cast<int>(kSettle_s / kPeriod); ++k) motor_period({0, 0, 0, 0}, false);
  std::fill(integral, integral + 4, 0.0);
  const auto pose = [&] {
    const double* q = d->qpos;  // free joint: x y z qw qx qy qz
    const double psi = std::atan2(2 * (q[3] * q[6] + q[4] * q[5]), 1 - 2 * (q[5] * q[5] + q[6] * q[6]));
    return std::array<double, 3>{q[0], q[1], psi};
  };
  const auto p0 = pose();
  std::ofstream out(argv[3]);
  out << "t_s,x_m,y_m,psi_rad\n";
  out.precision(17);
  bool locked = false;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto p = pose();
    out << t[k] << ',' << p[0] - p0[0] << ',' << p[1] - p0[1] << ',' << p[2] - p0[2] << '\n';
    if (k + 1 == t.size()) break;
    const bool faulty = t[k] >= onset_s - 1e-9;
    if (faulty && fault == "locked" && !locked) {
      m->dof_damping[dof[fault_wheel]] = kLockDamping_Nms;
      locked = true;
    }
    const int periods = static_cast<int>(std::lround((t[k + 1] - t[k]) / kPeriod));
    for (int n = 0; n < periods; ++n) motor_period(qdot[k], faulty);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
