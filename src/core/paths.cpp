#include "ftcsim/core/paths.hpp"

#include <algorithm>
#include <cmath>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/core/reference.hpp"

namespace ftcsim {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 left_normal(const Vec2& u) { return {-u.y(), u.x()}; }
Field point_key(std::size_t i) { return Field(FieldId::trajectory_points, static_cast<std::int64_t>(i)); }
std::string point_text(const Vec3& p) { return "[" + format_number(p.x()) + ", " + format_number(p.y()) + "]"; }

// v rounded down to `digits` significant digits, so that the value a message suggests is accepted.
double round_down(double v, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - (digits - 1));
  return std::floor(v / unit * (1 + limits::kPathRelTol)) * unit;
}

// Appends the speed phases of one piece: from v0 up towards its limit and down to v1 at +-a (a trapezoid, or a
// triangle when the piece is too short to reach the limit). t: the time at the piece's start, advanced.
void profile_piece(PathPlan& plan, int k, double v0, double v1, double a, double& t) {
  const PathPiece& pc = plan.pieces[static_cast<std::size_t>(k)];
  const double vp = std::min(pc.v_limit_m_s, std::sqrt(a * pc.length_m + 0.5 * (v0 * v0 + v1 * v1)));
  const double d1 = (vp * vp - v0 * v0) / (2 * a), d3 = (vp * vp - v1 * v1) / (2 * a);
  const double d2 = std::max(0.0, pc.length_m - d1 - d3);
  double s = pc.s0_m;
  if (vp > v0) {
    plan.phases.push_back({t, s, v0, a, k});
    t += (vp - v0) / a;
    s += d1;
  }
  if (d2 > 0) {
    plan.phases.push_back({t, s, vp, 0.0, k});
    t += d2 / vp;
    s += d2;
  }
  if (vp > v1) {
    plan.phases.push_back({t, s, vp, -a, k});
    t += (vp - v1) / a;
  }
}

// Where the path is at time t: the point, its unit tangent, the speed and tangential acceleration along it.
struct PathPoint {
  Vec2 p_m, tangent, normal_accel_m_s2;
  double s_m, v_m_s, a_m_s2, psi_tangent_rad, psi_tangent_rate_rad_s;
};

PathPoint locate(const PathPlan& plan, double t) {
  double s = 0, v = 0, a = 0;
  std::size_t k = 0;
  if (t >= plan.end_time_s) {
    k = plan.pieces.size() - 1;
    s = plan.length_m;
  } else if (t > 0) {
    const auto it = std::upper_bound(plan.phases.begin(), plan.phases.end(), t,
                                     [](double x, const SpeedPhase& ph) { return x < ph.t0_s; }) - 1;
    const double tau = t - it->t0_s;
    v = std::max(0.0, it->v0_m_s + it->a_m_s2 * tau);
    s = it->s0_m + it->v0_m_s * tau + 0.5 * it->a_m_s2 * tau * tau;
    a = it->a_m_s2;
    k = static_cast<std::size_t>(it->piece);
  }
  const PathPiece& pc = plan.pieces[k];
  const double ls = std::clamp(s - pc.s0_m, 0.0, pc.length_m);
  PathPoint out;
  out.s_m = pc.s0_m + ls;
  out.v_m_s = v;
  out.a_m_s2 = a;
  if (!pc.arc) {
    out.p_m = pc.p0_m + pc.dir * ls;
    out.tangent = pc.dir;
    out.normal_accel_m_s2 = Vec2::Zero();
    out.psi_tangent_rad = pc.psi0_rad;
    out.psi_tangent_rate_rad_s = 0;
  } else {
    const double phi = pc.phi0_rad + pc.turn * ls / pc.radius_m;
    const Vec2 radial(std::cos(phi), std::sin(phi));
    out.p_m = pc.center_m + pc.radius_m * radial;
    out.tangent = pc.turn * left_normal(radial);
    out.normal_accel_m_s2 = -radial * (v * v / pc.radius_m);  // centripetal, toward the centre
    out.psi_tangent_rad = pc.psi0_rad + pc.turn * ls / pc.radius_m;
    out.psi_tangent_rate_rad_s = pc.turn * v / pc.radius_m;
  }
  return out;
}

}  // namespace

void Waypoints::derive() {
  const std::size_t n = points.size();
  if (n < 2)
    throw ScenarioError(FieldId::trajectory_points, "a path needs at least 2 waypoints", std::to_string(n) + " waypoint(s)",
                        "a list of 2 or more [x m, y m] points");
  const double r = blend_radius_m, vmax = max_speed_m_s, amax = max_acceleration_m_s2;
  const bool blend = r > 0;

  // Segments, and the turn at each interior waypoint (+ counter-clockwise).
  std::vector<Vec2> u(n - 1);
  std::vector<double> len(n - 1), turn(n, 0.0), cut(n, 0.0);  // cut: tangent length a blend takes from each side
  for (std::size_t j = 0; j < n; ++j)
    if (!(points[j].head<2>().cwiseAbs().maxCoeff() <= limits::kMaxPathCoordinate_m))
      throw ScenarioError(point_key(j), "is too far from the origin: every length and time of the path must be finite",
                          point_text(points[j]),
                          "|x|, |y| <= " + format_number(limits::kMaxPathCoordinate_m) + " m");
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec2 d = points[j + 1].head<2>() - points[j].head<2>();
    len[j] = d.norm();
    if (!(len[j] > 0))
      throw ScenarioError(point_key(j + 1), "repeats the waypoint before it: a segment of zero length",
                          point_text(points[j + 1]), "a point different from points." + std::to_string(j));
    u[j] = d / len[j];
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    turn[i] = std::atan2(cross(u[i - 1], u[i]), u[i - 1].dot(u[i]));
    if (!blend || std::abs(turn[i]) <= limits::kStraightTurn_rad) continue;
    if (std::abs(turn[i]) >= kPi - limits::kReversalTurnMargin_rad)
      throw ScenarioError(point_key(i), "the path turns back on itself here, so no blend arc can take the corner",
                          point_text(points[i]) + ", a turn of 180 deg",
                          "a turn below 180 deg, or blend_radius: 0 (stop at every waypoint)");
    cut[i] = r * std::tan(std::abs(turn[i]) / 2);
  }
  if (blend) {
    // The largest radius every corner can take: the blends at both ends of a segment share its length.
    double r_fit = kUnlimited;
    std::size_t worst = 0;
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const double per_m = (cut[j] + cut[j + 1]) / r;  // tangent lengths per metre of radius
      if (per_m > 0 && len[j] / per_m < r_fit) {
        r_fit = len[j] / per_m;
        worst = j;
      }
    }
    if (r > r_fit * (1 + limits::kPathRelTol))
      throw ScenarioError(FieldId::trajectory_blend_radius,
                          "the blend arcs do not fit: at points." + std::to_string(worst) + " and points." +
                              std::to_string(worst + 1) + " they need " +
                              format_significant(cut[worst] + cut[worst + 1], 6) + " m of a segment " +
                              format_significant(len[worst], 6) + " m long",
                          format_number(r) + " m",
                          "at most " + format_significant(round_down(r_fit, 6), 6) + " m (the largest that fits)");
  }

  auto pp = std::make_shared<PathPlan>();
  std::vector<bool> stop_before;  // a waypoint where the path stops lies before this piece
  pp->station_s_m.assign(n, 0.0);
  double s = 0, psi = std::atan2(u[0].y(), u[0].x());
  Vec2 cur = points[0].head<2>();
  bool stop_pending = false;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if (j > 0) psi += turn[j];  // the tangent heading, unwrapped
    const Vec2 end = points[j + 1].head<2>() - u[j] * cut[j + 1];
    const double line_len = std::max(0.0, len[j] - cut[j] - cut[j + 1]);
    if (line_len > 0) {
      PathPiece pc;
      pc.p0_m = cur;
      pc.dir = u[j];
      pc.s0_m = s;
      pc.length_m = line_len;
      pc.v_limit_m_s = vmax;
      pc.psi0_rad = psi;
      pp->pieces.push_back(pc);
      stop_before.push_back(stop_pending);
      stop_pending = false;
      s += line_len;
    }
    if (j + 2 == n) break;
    const std::size_t i = j + 1;  // the interior waypoint at the end of this segment
    if (cut[i] > 0) {
      PathPiece pc;
      pc.arc = true;
      pc.turn = turn[i] > 0 ? 1.0 : -1.0;
      pc.radius_m = r;
      pc.p0_m = end;
      pc.center_m = end + pc.turn * r * left_normal(u[j]);
      pc.phi0_rad = std::atan2(end.y() - pc.center_m.y(), end.x() - pc.center_m.x());
      pc.s0_m = s;
      pc.length_m = r * std::abs(turn[i]);
      pc.v_limit_m_s = std::min(vmax, std::sqrt(amax * r));  // centripetal v^2 / r <= max_acceleration
      pc.psi0_rad = psi;
      pp->pieces.push_back(pc);
      stop_before.push_back(stop_pending);
      stop_pending = false;
      pp->station_s_m[i] = s + pc.length_m / 2;
      s += pc.length_m;
      cur = points[i].head<2>() + u[i] * cut[i];
    } else {
      pp->station_s_m[i] = s;
      cur = points[i].head<2>();
      stop_pending = stop_pending || !blend;
    }
  }
  pp->station_s_m[n - 1] = s;
  pp->length_m = s;

  // Speeds at the piece boundaries: 0 at the ends and at stops, else the lower of the two limits; then the
  // forward and backward passes keep every change within max_acceleration.
  const std::size_t P = pp->pieces.size();
  std::vector<double> vb(P + 1, 0.0);
  for (std::size_t k = 1; k < P; ++k)
    vb[k] = stop_before[k] ? 0.0 : std::min(pp->pieces[k - 1].v_limit_m_s, pp->pieces[k].v_limit_m_s);
  for (std::size_t k = 1; k <= P; ++k)
    vb[k] = std::min(vb[k], std::sqrt(vb[k - 1] * vb[k - 1] + 2 * amax * pp->pieces[k - 1].length_m));
  for (std::size_t k = P; k-- > 0;)
    vb[k] = std::min(vb[k], std::sqrt(vb[k + 1] * vb[k + 1] + 2 * amax * pp->pieces[k].length_m));
  double t = 0;
  for (std::size_t k = 0; k < P; ++k) profile_piece(*pp, static_cast<int>(k), vb[k], vb[k + 1], amax, t);
  if (!std::isfinite(t))  // a max_speed or max_acceleration so small that the path never ends
    throw ScenarioError(FieldId::trajectory_max_speed, "makes the path's duration infinite", format_number(vmax) + " m/s",
                        "a max_speed and max_acceleration that take the path in finite time");
  pp->end_time_s = t;
  plan = std::move(pp);
}

Reference Waypoints::at(double t) const {
  const PathPoint q = locate(*plan, t);
  Reference r;
  r.eta_d.head<2>() = q.p_m;
  r.eta_d_dot.head<2>() = q.tangent * q.v_m_s;
  switch (heading) {
    case HeadingMode::fixed:
      r.eta_d(2) = heading_rad;
      r.eta_d_dot(2) = 0;
      break;
    case HeadingMode::tangent:
      r.eta_d(2) = q.psi_tangent_rad;
      r.eta_d_dot(2) = q.psi_tangent_rate_rad_s;
      break;
    case HeadingMode::waypoints: {
      // psi is linear in arc length between the stations at which the waypoints are passed.
      const std::vector<double>& S = plan->station_s_m;
      const std::size_t i = std::min<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), q.s_m) - S.begin()), S.size() - 1);
      const std::size_t i0 = i == 0 ? 0 : i - 1, i1 = i0 + 1;
      const double slope = (points[i1](2) - points[i0](2)) / (S[i1] - S[i0]);  // [rad/m]
      r.eta_d(2) = points[i0](2) + slope * (q.s_m - S[i0]);
      r.eta_d_dot(2) = slope * q.v_m_s;
      break;
    }
  }
  return r;
}

Vec2 Waypoints::accel_m_s2(double t) const {
  const PathPoint q = locate(*plan, t);
  return q.tangent * q.a_m_s2 + q.normal_accel_m_s2;
}

// --- sampled ---

void Sampled::derive() {
  const SampleTable& tb = *table;
  const std::size_t n = tb.t_s.size();
  if (n < 2)
    throw ScenarioError(FieldId::trajectory_samples, "a sampled reference needs at least 2 rows", std::to_string(n) + " row(s)",
                        "2 or more rows of t, x, y, psi");
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (!(tb.t_s[i + 1] > tb.t_s[i]))
      throw ScenarioError(Field(FieldId::trajectory_samples, static_cast<std::int64_t>(i + 1)), "t does not increase",
                          format_number(tb.t_s[i + 1]) + " s after " + format_number(tb.t_s[i]) + " s",
                          "strictly increasing times");
  second_derivative.reset();
  if (interpolation != Interpolation::cubic || !tb.eta_dot.empty()) return;
  // Natural cubic spline: moments M with M_0 = M_{n-1} = 0, from the tridiagonal system (Thomas algorithm).
  std::vector<Vec3> M(n, Vec3::Zero()), rhs(n, Vec3::Zero());
  std::vector<double> diag(n, 1.0), upper(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = tb.t_s[i] - tb.t_s[i - 1], h1 = tb.t_s[i + 1] - tb.t_s[i];
    const Vec3 r = 6 * ((tb.eta[i + 1] - tb.eta[i]) / h1 - (tb.eta[i] - tb.eta[i - 1]) / h0);
    // Row i: h0 M_{i-1} + 2 (h0 + h1) M_i + h1 M_{i+1} = r; eliminate M_{i-1} with row i-1.
    const double lower = i == 1 ? 0.0 : h0;
    const double w = i == 1 ? 0.0 : lower / diag[i - 1];
    diag[i] = 2 * (h0 + h1) - w * upper[i - 1];
    upper[i] = i + 2 == n ? 0.0 : h1;
    rhs[i] = r - w * rhs[i - 1];
  }
  for (std::size_t i = n - 1; i-- > 1;) M[i] = (rhs[i] - upper[i] * M[i + 1]) / diag[i];
  second_derivative = std::make_shared<const std::vector<Vec3>>(std::move(M));
}

namespace {

struct SampledPoint {
  Vec3 eta, eta_dot, eta_ddot;
};

SampledPoint evaluate(const Sampled& sm, double t) {
  const SampleTable& tb = *sm.table;
  const std::size_t n = tb.t_s.size();
  if (t < tb.t_s.front()) return {tb.eta.front(), Vec3::Zero(), Vec3::Zero()};
  if (t > tb.t_s.back()) return {tb.eta.back(), Vec3::Zero(), Vec3::Zero()};
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(tb.t_s.begin(), tb.t_s.end(), t) - tb.t_s.begin()), n - 1) - 1;
  const double t0 = tb.t_s[i], t1 = tb.t_s[i + 1], h = t1 - t0, u = (t - t0) / h;
  const Vec3 &y0 = tb.eta[i], &y1 = tb.eta[i + 1];
  const bool given = !tb.eta_dot.empty();
  SampledPoint q;
  if (sm.interpolation == Interpolation::linear) {
    q.eta = y0 + (y1 - y0) * u;
    if (given) {
      q.eta_dot = tb.eta_dot[i] + (tb.eta_dot[i + 1] - tb.eta_dot[i]) * u;
      q.eta_ddot = (tb.eta_dot[i + 1] - tb.eta_dot[i]) / h;
    } else {
      q.eta_dot = (y1 - y0) / h;
      q.eta_ddot.setZero();
    }
  } else if (given) {
    // Cubic Hermite through the given positions and velocities.
    const Vec3 m0 = tb.eta_dot[i] * h, m1 = tb.eta_dot[i + 1] * h;
    const double u2 = u * u, u3 = u2 * u;
    q.eta = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * m1;
    q.eta_dot = ((6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * y1 + (3 * u2 - 2 * u) * m1) / h;
    q.eta_ddot = ((12 * u - 6) * y0 + (6 * u - 4) * m0 + (-12 * u + 6) * y1 + (6 * u - 2) * m1) / (h * h);
  } else {
    const std::vector<Vec3>& M = *sm.second_derivative;
    const double a = t1 - t, b = t - t0;
    q.eta = M[i] * (a * a * a / (6 * h)) + M[i + 1] * (b * b * b / (6 * h)) + (y0 / h - M[i] * (h / 6)) * a +
            (y1 / h - M[i + 1] * (h / 6)) * b;
    q.eta_dot = -M[i] * (a * a / (2 * h)) + M[i + 1] * (b * b / (2 * h)) + (y1 - y0) / h - (M[i + 1] - M[i]) * (h / 6);
    q.eta_ddot = (M[i] * a + M[i + 1] * b) / h;
  }
  return q;
}

}  // namespace

Reference Sampled::at(double t) const {
  const SampledPoint q = evaluate(*this, t);
  return {Pose(q.eta), q.eta_dot};
}

Vec2 Sampled::accel_m_s2(double t) const { return evaluate(*this, t).eta_ddot.head<2>(); }

}  // namespace ftcsim
