"""The Python package against the C library: the same numbers bit for bit, zero-copy NumPy
views, actuators swapped by name, the robots' metrics under the CLI's JSON names, errors as
exceptions carrying sprung's message, threads running separate models, and any robot dropped as
the CLI drops it."""
import json
import os
import re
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


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
def test_backend_is_the_cli_option():
    # backend= builds the robot on the native backend exactly as `--backend native` does; the two
    # backends agree to round-off (tests/test_backends.c), not bit for bit
    py = sprung.biobiped.drop(variant="stiff", height=0.1, t_max=0.6, backend="native")
    cli = json.loads(subprocess.run([CLI, "drop", "--variant", "stiff", "--height", "0.1", "--t-max", "0.6",
                                     "--backend", "native", "--json"], check=True, capture_output=True,
                                    text=True).stdout)
    assert py == cli and py["backend"] == "native"
    bullet = sprung.biobiped.drop(variant="stiff", height=0.1, t_max=0.6)
    assert bullet["backend"] == "bullet"
    assert abs(py["peak_grf"] - bullet["peak_grf"]) <= 1e-6 * bullet["peak_grf"]
    walk = sprung.walk(duration=0.2, backend="native")
    assert walk["backend"] == "native"
    with pytest.raises(sprung.Error, match="backend"):
        sprung.biobiped.drop(variant="stiff", height=0.1, t_max=0.1, backend="ode")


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


# ---------------------------------------------------------------- any robot (issue 26)

BOX = """<?xml version="1.0"?>
<robot name="box">
  <link name="box">
    <inertial><mass value="2.0"/><inertia ixx="0.02" iyy="0.03" izz="0.04"/></inertial>
    <collision><origin xyz="0.01 -0.02 0.03" rpy="0.3 -0.2 0.5"/><geometry><box size="0.2 0.1 0.05"/></geometry></collision>
  </link>
</robot>
"""


def box_corners_z(d):
    """the world heights of the box's eight corners (the collision frame above, by hand)"""
    pos, rot = d.body_pose("box")
    r, p, y = 0.3, -0.2, 0.5
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    rg = rz @ ry @ rx  # URDF's rpy: R = Rz(y) Ry(p) Rx(r)
    half = np.array([0.1, 0.05, 0.025])
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    local = np.array([0.01, -0.02, 0.03]) + (signs * half) @ rg.T
    return (pos + local @ rot.T)[:, 2]


def test_load_urdf_options():
    path = os.path.join(URDF, "double_pendulum.urdf")
    welded = sprung.load_urdf(path).compile()
    assert sprung.load_urdf(path, root="file").compile().nq == welded.nq
    assert sprung.load_urdf(path, root="floating").compile().nq == welded.nq + 7
    assert sprung.load_urdf(path, root="planar").compile().nq == welded.nq + 3
    assert sprung.load_urdf(path, root="planar_xz").compile().nq == welded.nq + 2
    assert sprung.load_urdf(path, root="slider").compile().nq == welded.nq + 1
    assert sprung.load_urdf(path, root="auto").compile().nq == welded.nq + 7  # floating where the file welds it
    biped = os.path.join(URDF, "biped7.urdf")
    assert sprung.load_urdf(biped).compile().ncontact > 0
    assert sprung.load_urdf(biped, contact="none").compile().ncontact == 0
    assert sprung.parse_urdf(open(path).read(), root="slider").compile().nq == welded.nq + 1
    for kw, name, choice in ((dict(root="hovering"), "root=", "'floating'"), (dict(root=3), "root=", "'planar_xz'"),
                             (dict(contact="mesh"), "contact=", "'collision'")):
        with pytest.raises(sprung.Error, match=name) as e:
            sprung.load_urdf(path, **kw)
        assert choice in str(e.value)
        with pytest.raises(sprung.Error, match=name):
            sprung.parse_urdf(open(path).read(), **kw)


def test_place_puts_the_lowest_corner_at_the_height():
    spec = sprung.parse_urdf(BOX, root="floating", contact="collision")
    spec.place(0.3)
    d = spec.compile().data()
    z = box_corners_z(d)
    assert abs(z.min() - 0.3) < 1e-12 and z.max() > 0.3 + 0.05
    with pytest.raises(sprung.Error, match=r"place\(-0.1\): placement height -0.1 m must be finite and >= 0"):
        spec.place(-0.1)


def test_add_contact():
    spec = sprung.parse_urdf(BOX, root="floating", contact="none")
    c = spec.add_contact("box", pos=(0.1, 0.05, -0.025), radius=0.01, k=2e4, c=50, friction="coulomb", mu_k=0.5)
    spec.add_contact("box", pos=(-0.1, -0.05, -0.025), name="corner2")
    m = spec.compile()
    assert c == 0 and m.ncontact == 2 and m.contact_names[1] == "corner2"
    spec.place(0.0)  # the lowest point of the lower sphere on the ground
    d = spec.compile().data()
    pos, rot = d.body_pose("box")
    assert abs(min((pos + rot @ np.array(p))[2] - r for p, r in (((0.1, 0.05, -0.025), 0.01),
                                                              ((-0.1, -0.05, -0.025), 0.0)))) < 1e-12
    for kw, key in ((dict(stiffness=1.0), "stiffness"), (dict(k=-1.0), "stiffness k must be positive"), (dict(friction="sticky"), "friction")):
        with pytest.raises(sprung.Error, match=key):
            spec.add_contact("box", **kw)
    with pytest.raises(sprung.Error, match="no link named 'lid'"):
        spec.add_contact("lid")
    assert spec.compile().ncontact == 2  # the failed ones added nothing


def cli_drop(path, *args):
    return subprocess.run([CLI, "drop", str(path)] + list(args) + ["--json"], capture_output=True, text=True)


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
@pytest.mark.parametrize("case", ["box", "biped7", "biped7_hold", "go2"])
def test_drop_any_is_the_cli_json(tmp_path, case):
    """every value of sprung.drop(...) == `sprung drop MODEL --height H --json`, parsed"""
    if case == "box":
        path = tmp_path / "box.urdf"
        path.write_text(BOX)  # welded by the file: floating with its collision box (root and contact auto)
        # 2 s: the tilted box lands on a corner and rocks before it rests (Hunt-Crossley damping)
        py, args = sprung.drop(str(path), 0.2, duration=2.0), ["--height", "0.2", "--duration", "2"]
    elif case == "biped7":
        path = os.path.join(URDF, "biped7.urdf")
        py, args = sprung.drop(path, 0.1), ["--height", "0.1"]
    elif case == "go2":  # a public robot as published: DAE and STL meshes, collision contact
        path = os.path.join(SRC, "tests", "data", "robots", "example-robot-data", "robots", "go2_description", "urdf",
                            "go2.urdf")
        py, args = sprung.drop(path, 0.3, duration=0.4, hold="auto"), ["--height", "0.3", "--duration", "0.4",
                                                                        "--hold", "auto"]
    else:
        path = os.path.join(URDF, "biped7.urdf")
        py = sprung.drop(path, 0.05, duration=0.8, dt=2e-4, integrator="rk4", hold=(40, 0.5), root="planar")
        args = ["--height", "0.05", "--duration", "0.8", "--dt", "2e-4", "--integrator", "rk4", "--hold", "40,0.5",
                "--root", "planar"]
    out = cli_drop(path, *args)
    assert out.returncode == 0, out.stderr
    cli = json.loads(out.stdout)
    assert py.keys() == cli.keys()
    for k in cli:
        assert py[k] == cli[k], k
    assert py["touched"] and py["feet"] and py["peak_grf"] > py["weight"] > 0
    if case == "box":
        assert py["mass"] == 2.0 and list(py["feet"]) == ["box"] and abs(py["grf_rest"] / py["weight"] - 1) < 0.05
    if case == "biped7_hold":
        assert py["integrator"] == "rk4" and py["dt"] == 2e-4


@pytest.mark.skipif(not CLI, reason="needs the sprung CLI (SPRUNG_CLI)")
def test_drop_never_touching_raises(tmp_path):
    path = tmp_path / "box.urdf"
    path.write_text(BOX)
    msg = "nothing touched the ground in 0.2 s (no ground force): the lowest contact point started 0.1 m above it"
    with pytest.raises(sprung.Error, match=re.escape(msg)):  # welded 10 cm above the ground
        sprung.drop(path, 0.1, duration=0.2, root="fixed", contact="collision")
    out = cli_drop(path, "--height", "0.1", "--duration", "0.2", "--root", "fixed", "--contact", "collision")
    assert out.returncode == 1 and msg in out.stderr


def test_drop_a_spec_and_bad_options():
    path = os.path.join(URDF, "biped7.urdf")
    by_path = sprung.drop(path, 0.1, duration=0.5)
    assert sprung.drop(sprung.load_urdf(path, root="auto"), 0.1, duration=0.5) == by_path
    with pytest.raises(sprung.Error, match="root, contact: load_urdf's options"):
        sprung.drop(sprung.load_urdf(path), 0.1, root="floating", contact="none")
    with pytest.raises(sprung.Error, match="hold="):
        sprung.drop(path, 0.1, hold=(0, 1))
    with pytest.raises(sprung.Error, match="root="):
        sprung.drop(path, 0.1, root="welded")
    with pytest.raises(sprung.Error, match=r"sprung.biobiped.drop\(variant='bsea'"):
        sprung.drop("bsea", 0.1)


def test_joint_values_by_name():
    m = sprung.load_urdf(os.path.join(URDF, "biped7.urdf"), root="floating").compile()
    d = m.data()
    knee = m.joint("knee_l")
    d.joint("knee_l").q = -0.4
    d.joint("knee_l").qd = 1.5
    d.joint("knee_l").tau = 2.0
    assert d.q[knee.qadr] == -0.4 and d.qd[knee.dadr] == 1.5 and d.qfrc_applied[knee.dadr] == 2.0
    d.step(5)
    assert d.joint("knee_l").q == d.q[knee.qadr] and d.joint("knee_l").qd == d.qd[knee.dadr]
    root = d.joint(m.joint_names[0])  # the floating root: views on its 7 coordinates and 6 velocities
    assert root.q.shape == (7,) and root.qd.shape == (6,)
    root.q[2] = 1.25
    assert d.q[m.joint(m.joint_names[0]).qadr + 2] == 1.25
    with pytest.raises(sprung.Error, match=r"unknown joint 'kne' \(joints: root, hip_l, knee_l"):
        d.joint("kne")
    with pytest.raises(sprung.Error, match="finite"):
        d.joint("knee_l").q = float("nan")
    with pytest.raises(sprung.Error, match="needs 1 value"):
        d.joint("knee_l").q = [1.0, 2.0]


def test_actuator_index_bounds():
    """Data.actuator(i) refuses an index outside the model's actuators (it read foreign memory)"""
    d = sprung.load_urdf(os.path.join(URDF, "biped7.urdf")).compile().data()
    n = d.model.nact
    for i in (n, n + 10**6, -1):
        with pytest.raises(sprung.Error, match="out of range"):
            d.actuator(i)
