"""The Python package against the C library: the same numbers bit for bit, zero-copy NumPy
views, actuators swapped by name, the robots' metrics under the CLI's JSON names, errors as
exceptions carrying sprung's message, and threads running separate models."""
import json
import os
import subprocess
import threading
import tracemalloc

import numpy as np
import pytest

import sprung

SRC = os.environ.get("SPRUNG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
URDF = os.path.join(SRC, "examples", "urdf")
CLI = os.environ.get("SPRUNG_CLI")
REF = os.environ.get("SPRUNG_PY_REF")
PLUGIN = os.environ.get("SPRUNG_USER_PLUGIN")


def c_reference(model, n, integrator):
    out = subprocess.run([REF, model, str(n), integrator], check=True, capture_output=True, text=True).stdout.split("\n")
    return float(out[0]), np.array([float(v) for v in out[1].split()]), np.array([float(v) for v in out[2].split()])


@pytest.mark.skipif(not REF, reason="needs the C reference program (SPRUNG_PY_REF)")
@pytest.mark.parametrize("name,n,integrator", [("biped7.urdf", 3000, "euler"), ("biped7.urdf", 1500, "rk4"),
                                               ("bsea_pendulum.urdf", 2000, "-"), ("double_pendulum.urdf", 4000, "rk4")])
def test_same_bits_as_c(name, n, integrator):
    """Independent computation: the same model stepped by a C program; equality is exact."""
    path = os.path.join(URDF, name)
    t, q, qd = c_reference(path, n, integrator)
    spec = sprung.load_urdf(path)
    if integrator != "-":
        spec.set_timestep(spec.compile().timestep, integrator)
    d = spec.compile().data()
    d.step(n)
    assert d.time == t
    assert np.array_equal(d.q, q) and np.array_equal(d.qd, qd)
    # and one step per Python call gives the same bits as the C loop
    d.reset()
    for _ in range(n):
        d.step()
    assert np.array_equal(d.q, q) and np.array_equal(d.qd, qd)


def test_views_are_zero_copy():
    d = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile().data()
    q = d.q
    assert d.q is q and not q.flags.owndata
    q[0] = 0.123  # writes the C array itself
    assert d._ptr().q[0] == 0.123
    d.step(10)
    assert q[0] == d._ptr().q[0]
    assert not d.qdd.flags.writeable
    with pytest.raises(ValueError):
        d.qdd[0] = 1.0
    with pytest.raises(sprung.Error, match="read-only"):
        d.qdd = np.zeros(d.model.nv)


def test_reading_state_allocates_nothing():
    d = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile().data()
    for _ in range(10):  # warm caches
        d.q, d.qd
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(10000):
        d.q
        d.qd
        d.con_force
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename") if s.size_diff > 0)
    assert grown < 2048, grown  # a few tracemalloc-internal frames at most, nothing per read


def test_state_assignment_is_checked():
    m = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile()
    d = m.data()
    d.q = np.zeros(m.nq)
    assert np.all(d.q == 0)
    with pytest.raises(sprung.Error, match=r"shape \(%d,\)" % m.nq):
        d.q = np.zeros(m.nq + 1)
    with pytest.raises(sprung.Error, match="dtype"):
        d.qd = np.array(["a"] * m.nv)
    with pytest.raises(sprung.Error, match="finite"):
        d.qd = np.full(m.nv, np.nan)


def test_names_ids_and_errors():
    m = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile()
    j = m.joint(m.joint_names[1])
    assert j.name == m.joint_names[1] and j.id == 1
    assert m.coord_names[j.qadr] == j.name
    with pytest.raises(sprung.Error, match="unknown joint 'nope'"):
        m.joint("nope")
    with pytest.raises(sprung.Error, match="cannot open"):
        sprung.load_urdf("/nonexistent/robot.urdf")
    with pytest.raises(sprung.Error, match="no actuator plugin named 'nope'"):
        sprung.plugin("nope")
    spec = sprung.load_urdf(os.path.join(URDF, "bsea_pendulum.urdf"))
    with pytest.raises(sprung.Error, match="no actuator plugin"):
        spec.add_actuator(spec.joint_names()[-1], "nope")
    with pytest.raises(sprung.Error, match="unknown integrator"):
        spec.set_timestep(1e-4, "leapfrog")


def test_backend_option():
    # the native backend gives the same motion as Bullet's to round-off
    qs = []
    for backend in ("bullet", "native"):
        spec = sprung.load_urdf(os.path.join(URDF, "double_pendulum.urdf"))
        spec.set_timestep(1e-4, "rk4", backend=backend)
        d = spec.compile().data()
        d.step(2000)
        qs.append(d.q.copy())
    assert np.max(np.abs(qs[0] - qs[1])) < 1e-10
    with pytest.raises(sprung.Error, match="unknown backend"):
        sprung.load_urdf(os.path.join(URDF, "double_pendulum.urdf")).set_timestep(1e-4, backend="ode")


def test_freed_model_raises():
    m = sprung.load_urdf(os.path.join(URDF, "double_pendulum.urdf")).compile()
    d = m.data()
    d.step(10)
    stale = d.q
    kept = stale.copy()
    m.free()
    import gc
    gc.collect()
    assert np.array_equal(stale, kept)  # a view held past free() still reads live memory
    with pytest.raises(sprung.Error, match="freed"):
        d.step()
    with pytest.raises(sprung.Error, match="freed"):
        d.q
    with pytest.raises(sprung.Error, match="freed"):
        m.data()


def test_plugins_and_swapping_actuators():
    names = [p["name"] for p in sprung.plugins()]
    assert {"bsea", "stiff", "spring", "impedance"} <= set(names)
    bsea = sprung.plugin("bsea")
    assert any(p["name"] == "k" and p["unit"] == "N*m/rad" for p in bsea["params"])
    spec = sprung.load_urdf(os.path.join(URDF, "bsea_pendulum.urdf"))
    joint = [a for a in spec.actuators() if a["plugin"] == "bsea"][0]["joints"][0]
    spec.swap_actuator(joint, "spring", k=40.0)
    acts = spec.actuators()
    assert [a["plugin"] for a in acts] == ["spring"] and spec.param(acts[0]["id"], "k") == 40.0
    d = spec.compile().data()
    d.step(100)
    assert np.all(np.isfinite(d.q))
    with pytest.raises(sprung.Error, match="'k'"):
        spec.add_actuator(joint, "spring", name="extra", k=-1.0)  # out of range: the C library names the parameter
    assert [a["plugin"] for a in spec.actuators()] == ["spring"]  # the failed instance was removed


@pytest.mark.skipif(not PLUGIN, reason="needs the example user plugin (SPRUNG_USER_PLUGIN)")
def test_user_plugin_gives_the_builtin_trajectory():
    """Independent implementation: examples/user_plugin/my_bsea.c re-implements the b-SEA."""
    info = sprung.load_plugin(PLUGIN)
    path = os.path.join(URDF, "bsea_pendulum.urdf")
    runs = []
    for plugin in ("bsea", info["name"]):
        spec = sprung.load_urdf(path)
        joint = [a for a in spec.actuators() if a["plugin"] == "bsea"][0]["joints"][0]
        if plugin != "bsea":
            spec.swap_actuator(joint, plugin)
        spec.set_initial(joint, 30 * np.pi / 180)
        d = spec.compile().data()
        d.run_until(1.0)
        runs.append(d.q.copy())
    assert np.max(np.abs(runs[0] - runs[1])) < 1e-9


def test_dynamics_queries_agree():
    """M qdd + b = inverse dynamics (closed form identity); M symmetric positive definite."""
    d = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile().data()
    d.step(500)
    M, b = d.mass_matrix(), d.bias_forces()
    assert np.allclose(M, M.T, atol=1e-12)
    np.linalg.cholesky(M)
    qdd = np.linspace(-1, 1, d.model.nv)
    assert np.allclose(d.inverse_dynamics(qdd), M @ qdd + b, atol=1e-9)
    e = d.energy()
    assert abs(e["total"] - (e["kinetic"] + e["gravity"] + e["elastic"])) < 1e-9
    pos, rot = d.body_pose(0)
    assert np.allclose(rot @ rot.T, np.eye(3), atol=1e-12)


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
def test_drop_metrics_are_the_cli_json():
    py = sprung.biobiped.drop(variant="bsea", height=0.1)
    cli = json.loads(subprocess.run([CLI, "drop", "--variant", "bsea", "--height", "0.1", "--json"], check=True,
                                    capture_output=True, text=True).stdout)
    assert py == cli
    assert py["bounces"][0]["peak_grf"] > 100  # it lands


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
def test_drop_choices_are_the_cli_options():
    py = sprung.biobiped.drop(variant="bsea", height=0.1, t_max=0.6, posture="flat", stiction="foot", sole_points=2,
                              segments="light-legs")
    cli = json.loads(subprocess.run([CLI, "drop", "--variant", "bsea", "--height", "0.1", "--t-max", "0.6", "--posture",
                                     "flat", "--stiction", "foot", "--sole-points", "2", "--segments", "light-legs",
                                     "--json"], check=True, capture_output=True, text=True).stdout)
    assert py == cli


def test_drop_per_joint_bsea_stiffness():
    base = sprung.biobiped.drop(variant="bsea", height=0.1, t_max=0.6)
    # the per-joint stiffnesses at the common value are the common value (0 there means bsea_k)
    assert sprung.biobiped.drop(variant="bsea", height=0.1, t_max=0.6, bsea_joint_k=(87, 87, 87)) == base
    set2 = sprung.biobiped.drop(variant="bsea", height=0.1, t_max=0.6, bsea_joint_k=[87, 56, 56])
    assert set2["bounces"][0]["tau_joint"]["knee"] != base["bounces"][0]["tau_joint"]["knee"]
    for bad, name in ((dict(bsea_joint_k=(87, 56)), "bsea_joint_k"), (dict(bsea_joint_k=87), "bsea_joint_k"),
                      (dict(sole_points=1.5), "sole_points"), (dict(posture="upright"), "posture"),
                      (dict(segments="heavy"), "segments"), (dict(wings=2), "wings")):
        with pytest.raises(sprung.Error, match=name):
            sprung.biobiped.drop(variant="bsea", height=0.1, t_max=0.1, **bad)


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
def test_walk_metrics_are_the_cli_json():
    py = sprung.walk(gait="walk", compliance="knee", stiffness="Kc", duration=0.4)
    cli = json.loads(subprocess.run([CLI, "walk", "--compliance", "knee", "--stiffness", "Kc", "--duration", "0.4",
                                     "--json"], check=True, capture_output=True, text=True).stdout)
    py.pop("us_per_step"), cli.pop("us_per_step")  # a timing
    assert py == cli


def test_threads_run_separate_models():
    """Two threads, each its own model: the same bits as one after the other (the GIL is
    released inside every C call, so they can overlap)."""
    path = os.path.join(URDF, "biped7.urdf")

    def run(out, k):
        d = sprung.load_urdf(path).compile().data()
        d.step(4000)
        out[k] = d.q.copy()

    seq = [None, None]
    run(seq, 0)
    par = [None, None]
    ts = [threading.Thread(target=run, args=(par, k)) for k in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert np.array_equal(par[0], seq[0]) and np.array_equal(par[1], seq[0])


def test_divergence_is_an_exception():
    text = open(os.path.join(URDF, "double_pendulum.urdf")).read()
    spec = sprung.parse_urdf(text)
    spec.set_timestep(10.0)  # far too coarse: the state blows up
    d = spec.compile().data()
    with pytest.raises(sprung.Error):
        d.step(2000)
