"""Controller and estimator plug-ins from Python: the built-ins through them give the built-ins' results, their
inputs are what the loop has, and their errors stop the run naming the stage."""
import os

import numpy as np
import pytest

import ftcsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLES = os.path.join(ROOT, "scenarios", "examples")
ESTIMATED = os.path.join(EXAMPLES, "circle_one_fault_estimated.yaml")
LIMITS = os.path.join(EXAMPLES, "circle_one_fault_limits.yaml")
WEIGHTED = os.path.join(EXAMPLES, "circle_one_fault_weighted.yaml")
SHORT = {"simulation.duration": 25}


def test_the_builtin_law_through_the_controller_plug_in_gives_the_builtin():
    s = ftcsim.load(LIMITS, set=SHORT)  # the general loop on both sides: the same operations
    want = ftcsim.run(s).summary
    got = ftcsim.run(s, controller=lambda inp: inp.xi_c_builtin)
    assert got.metrics == want["metrics"]
    assert got.summary["plug_ins"] == {"controller": "test_the_builtin_law_through_the_controller_plug_in_gives_the_builtin.<locals>.<lambda>"}


def test_eq12_in_numpy_matches_the_builtin_law():
    s = ftcsim.load(WEIGHTED, set=SHORT)
    Kp = 2.0

    def eq12(inp):  # xi_c = J(psi)^T (eta_d_dot + Kp (eta_d - eta)), heading error to psi_c, wrapped
        e = inp.eta_d - inp.eta
        e[2] = np.remainder(inp.psi_c - inp.eta[2] + np.pi, 2 * np.pi) - np.pi
        v = inp.eta_d_dot + Kp * e
        c, si = np.cos(inp.eta[2]), np.sin(inp.eta[2])
        return [c * v[0] + si * v[1], -si * v[0] + c * v[1], v[2]]

    want, got = ftcsim.run(s).metrics, ftcsim.run(s, controller=eq12).metrics
    for stat in ("rms", "max_abs"):
        for key, value in want[stat].items():
            assert got[stat][key] == pytest.approx(value, rel=1e-9, abs=1e-15), (stat, key)


def test_the_controller_sees_the_reference_and_pose_of_the_time_series():
    s = ftcsim.load(LIMITS, set={"simulation.duration": 0.05})
    seen = []

    def law(inp):
        seen.append((inp.k, inp.t_s, inp.eta.copy(), inp.eta_d.copy(), inp.Hhat.copy(), inp.BH.shape))
        return inp.xi_c_builtin

    ts = ftcsim.run(s, timeseries=True, controller=law).timeseries
    assert [k for k, *_ in seen] == list(range(s.steps + 1))
    for k, t, eta, eta_d, Hhat, shape in seen:
        assert t == ts["t_s"][k] and shape == (3, 4)
        assert list(eta) == [ts["x_m"][k], ts["y_m"][k], ts["psi_rad"][k]]
        assert list(eta_d) == [ts["x_d_m"][k], ts["y_d_m"][k], ts["psi_d_rad"][k]]
        assert list(Hhat) == [1.0] * 4


def test_the_builtin_detector_through_the_estimator_plug_in_gives_the_builtin_health():
    s = ftcsim.load(ESTIMATED, set=SHORT)
    want = ftcsim.run(s)
    got = ftcsim.run(s, estimator=lambda inp: inp.Hhat_builtin)
    assert got.metrics == want.metrics
    assert got.summary["health_stage"]["events"][0]["detected"]
    # Its alarm is the fall of the known health, which the built-in makes once its estimate is confident.
    assert got.summary["health_stage"]["events"][0]["delay_s"] >= want.summary["health_stage"]["events"][0]["delay_s"]


def test_the_estimator_sees_the_encoders_of_the_time_series():
    s = ftcsim.load(ESTIMATED, set={"simulation.duration": 0.05})
    seen = []

    def det(inp):
        seen.append((inp.k, inp.dt_s, inp.m.copy(), inp.omega_meas.copy(), inp.B.copy(), inp.tau_meas.copy()))
        return np.ones(4)

    ts = ftcsim.run(s, timeseries=True, estimator=det).timeseries
    assert [k for k, *_ in seen] == list(range(s.steps))  # after every step; the last sample has none
    wheels = ["1_front_left", "2_rear_left", "3_rear_right", "4_front_right"]
    for k, dt, m, y, B, tau in seen:
        assert dt == s.dt_s and B.shape == (3, 4) and np.isnan(tau).all()  # no current sensor
        assert list(y) == [ts[f"omega_meas_{w}_rad_s"][k] for w in wheels]
        # Before the fault the delivered speed is the motor's: omega = lambda m with lambda = 1.
        assert list(m) == [ts[f"omega_{w}_rad_s"][k] for w in wheels]


def test_stage_errors_name_the_stage_and_keep_the_cause():
    s = ftcsim.load(ESTIMATED, set={"simulation.duration": 0.1})
    with pytest.raises(ftcsim.StageError) as e:
        ftcsim.run(s, controller=lambda inp: np.zeros(4))
    assert e.value.stage == "controller" and e.value.step == 0
    assert "returned shape (4,) (expected the twist [u m/s, v m/s, r rad/s], shape (3,))" in str(e.value)

    def boom(inp):
        if inp.k == 42:
            raise ZeroDivisionError("boom")
        return np.ones(4)

    with pytest.raises(ftcsim.StageError) as e:
        ftcsim.run(s, estimator=boom)
    assert e.value.stage == "estimator" and e.value.step == 42 and isinstance(e.value.__cause__, ZeroDivisionError)
    with pytest.raises(ftcsim.StageError, match=r"wheel 3 health is 2 \(expected 0..1\)"):
        ftcsim.run(s, estimator=lambda inp: [1, 1, 2, 1])
    with pytest.raises(ftcsim.StageError, match="estimator.*nan"):
        ftcsim.run(s, estimator=lambda inp: [1, 1, np.nan, 1])
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.run(ftcsim.load(LIMITS), estimator=lambda inp: inp.Hhat_builtin)
    assert e.value.key == "controller.health" and "estimated" in str(e.value)
    with pytest.raises(TypeError, match="controller: expected a callable"):
        ftcsim.run(s, controller=3)


def test_the_benchmark_scores_a_controller_everywhere_and_an_estimator_where_the_health_is_estimated():
    r = ftcsim.benchmark(controller=lambda inp: inp.xi_c_builtin, name="law", methods=["weighted_pinv"])
    assert r.scores["law"]["scenarios"] == 13
    # The built-in law through the plug-in runs the general loop: the fast path's numbers to rounding (line of
    # sight in the side pair amplifies it most).
    assert r.scores["law"]["score"] == pytest.approx(1.0, abs=1e-6)
    r = ftcsim.benchmark(estimator=lambda inp: inp.Hhat_builtin, name="detector", methods=["weighted_pinv"])
    mine = [row for row in r.rows if row["method"] == "detector"]
    assert [row["scenario"] for row in mine] == ["10_estimated_health"]
    builtin = [row for row in r.rows if row["method"] == "weighted_pinv" and row["scenario"] == "10_estimated_health"][0]
    assert mine[0]["rms_pose_m"] == builtin["rms_pose_m"]  # the same known health, so the same run
    assert mine[0]["detection_delay_s"] >= builtin["detection_delay_s"]
