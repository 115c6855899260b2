"""ftcsim.Simulator, the step-by-step interface: driven with a run's own wheel speeds it retraces that run, a
batch's lanes are the single cases with their seeds, and bad input moves nothing."""
import copy
import os

import numpy as np
import pytest
import yaml

import ftcsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLES = os.path.join(ROOT, "scenarios", "examples")
ESTIMATED = os.path.join(EXAMPLES, "circle_one_fault_estimated.yaml")  # noisy encoders, health estimated
LIMITS = os.path.join(EXAMPLES, "circle_one_fault_limits.yaml")
WEIGHTED = os.path.join(EXAMPLES, "circle_one_fault_weighted.yaml")  # no limits
DYNAMIC = os.path.join(EXAMPLES, "dynamic_circle.yaml")
POSE = [("x_m", 0), ("y_m", 1), ("psi_rad", 2)]
WHEELS = ["1_front_left", "2_rear_left", "3_rear_right", "4_front_right"]


def short(path, duration):
    """The example cut to `duration` seconds, as a dict."""
    with open(path) as f:
        d = yaml.safe_load(f)
    d["simulation"]["duration"] = duration
    return d


@pytest.mark.parametrize("path,duration", [(ESTIMATED, 8.0), (LIMITS, 6.0), (DYNAMIC, 3.0)])
def test_driven_with_a_runs_own_speeds_it_retraces_the_run(path, duration):
    s = ftcsim.load(short(path, duration))
    qdot = []

    def record(inp):
        qdot.append(inp.builtin())
        return qdot[-1]

    r = ftcsim.run(s, timeseries=True, allocator=record)
    ts = r.timeseries
    assert len(qdot) == s.steps + 1
    sim = ftcsim.Simulator(s)
    o = sim.reset()
    for k in range(s.steps + 1):
        assert o.k == k and o.done == (k == s.steps)
        assert o.t_s == ts["t_s"][k]
        for name, j in POSE:
            assert o.eta[j] == ts[name][k]
            assert o.eta_d[j] == ts[name.replace("_", "_d_", 1)][k]
        for w, name in enumerate(WHEELS):
            assert o.H[w] == ts["health_" + name][k]
            assert o.Hhat[w] == ts["health_known_" + name][k]
            if k > 0:
                assert o.omega[w] == ts[f"omega_{name}_rad_s"][k - 1]
                if f"omega_meas_{name}_rad_s" in ts:
                    assert o.omega_meas[w] == ts[f"omega_meas_{name}_rad_s"][k - 1]
        if "x_meas_m" in ts and k < s.steps:  # the pose the next step's sensor draws, seen before it
            assert [o.eta_meas[j] for _, j in POSE] == [ts[n][k] for n in ("x_meas_m", "y_meas_m", "psi_meas_rad")]
        if k < s.steps:
            o = sim.step(qdot[k])
    got, want = sim.summary(), r.summary
    # The final sample held the last speeds where the run's allocator gave one more: the errors are the same.
    assert got["metrics"] == want["metrics"]
    assert got["plug_ins"] == {"allocator": "Simulator.step"}
    with pytest.raises(RuntimeError, match="over"):
        sim.step(qdot[-1])


def test_a_batch_is_its_lanes_alone():
    s = ftcsim.load(short(ESTIMATED, 1.5))
    seeds = [1, 2, 3, 99]
    batch = ftcsim.Simulator(s, batch=len(seeds))
    alone = [ftcsim.Simulator(s) for _ in seeds]
    ob = batch.reset(seeds)
    oa = [a.reset(seed) for a, seed in zip(alone, seeds)]
    rng = np.random.default_rng(5)
    while not ob.done.all():
        q = rng.uniform(-8.0, 8.0, size=(len(seeds), 4))
        ob = batch.step(q)
        oa = [a.step(q[i]) for i, a in enumerate(alone)]
        for i, o in enumerate(oa):
            for name in ftcsim.Observation.__slots__:
                assert np.array_equal(getattr(ob, name)[i], getattr(o, name)), name
    assert ob.k.dtype == np.int64 and ob.eta.shape == (4, 3) and ob.H.shape == (4, 4) and ob.done.dtype == bool
    assert batch.summary(2) == alone[2].summary()
    # The seed matters: the encoders' streams differ.
    assert not np.array_equal(ob.omega_meas[0], ob.omega_meas[1])
    # None: every lane the scenario's seed (1), as the example alone.
    o0 = batch.reset()
    assert np.array_equal(o0.eta, np.tile(alone[0].reset().eta, (4, 1)))


def test_lanes_that_diverge_or_end_later_are_masked():
    s = ftcsim.load(short(WEIGHTED, 0.5))
    sim = ftcsim.Simulator(s, batch=3)
    sim.reset()
    q = np.zeros((3, 4))
    q[1] = [3e8, 3e8, -3e8, -3e8]  # no limits: lane 1 flies off, 1.5e4 m a step, and diverges
    o = sim.step(q)
    for _ in range(100):
        if o.diverged[1]:
            break
        o = sim.step(q)
    stopped = copy.deepcopy(o)
    assert o.done[1] and not o.done[0]
    o = sim.step(q)
    assert o.k[1] == stopped.k[1] and np.array_equal(o.eta[1], stopped.eta[1])
    assert o.k[0] == stopped.k[0] + 1
    with pytest.raises(ftcsim.DivergedError):
        sim.summary(1)
    with pytest.raises(ValueError, match="not over"):
        sim.summary(0)
    o = sim.reset(lanes=[2])  # lane 2 starts again; 0 goes on, 1 stays diverged
    assert o.k[2] == 0 and o.k[0] == stopped.k[0] + 1 and o.diverged[1]
    lag = int(o.k[0])
    while not o.done[0]:
        o = sim.step(q)
    assert o.k[0] == s.steps and o.k[2] == s.steps - lag and not o.done[2]
    while not o.done[2]:
        o = sim.step(q)
    alone = ftcsim.Simulator(s)
    while not alone.observe().done:
        alone.step(np.zeros(4))
    assert sim.summary(0)["metrics"] == sim.summary(2)["metrics"] == alone.summary()["metrics"]
    with pytest.raises(IndexError):
        sim.reset(lanes=[3])
    with pytest.raises(ValueError, match="expected 2 seeds"):
        sim.reset([1], lanes=[0, 2])


def test_bad_input_moves_nothing():
    s = ftcsim.load(short(LIMITS, 0.5))
    sim = ftcsim.Simulator(s, batch=2)
    sim.reset([0, 1])
    q = np.ones((2, 4))
    q[1, 2] = np.nan
    with pytest.raises(ValueError, match="lane 1, wheel 3"):
        sim.step(q)
    assert list(sim.observe().k) == [0, 0]
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        sim.step(np.ones(4))
    with pytest.raises(TypeError, match="one seed per lane"):
        sim.reset(3)
    with pytest.raises(ValueError, match=r"seed\[1\]"):
        sim.reset([0, -1])
    with pytest.raises(ValueError, match="batch"):
        ftcsim.Simulator(s, batch=0)
    one = ftcsim.Simulator(s)
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        one.step([1, 2, 3])
    with pytest.raises(ValueError, match="not over"):
        one.summary()


def test_a_seed_the_faults_were_not_drawn_from_is_refused():
    d = short(LIMITS, 0.5)
    d["faults"][0]["onset"] = {"uniform": [0.1, 0.3]}
    d["simulation"]["seed"] = 4
    sim = ftcsim.Simulator(d)
    sim.reset(4)
    with pytest.raises(ftcsim.ScenarioError) as e:
        sim.reset(5)
    assert e.value.key == "simulation.seed" and "redraw" in str(e.value)


def test_rk4_with_a_continuous_hold_cannot_take_commands():
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.Simulator(os.path.join(EXAMPLES, "figure_eight_rk4.yaml"))
    assert e.value.key == "controller.hold"
