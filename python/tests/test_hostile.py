"""Issue 29, hostile use of the Python package: Ctrl-C during long calls (a child process gets
SIGINT and must stop within a second, keeping a consistent state) and one Data used by two
threads at once (the second gets RuntimeError, the first loses no step)."""
import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import sprung

SRC = os.environ.get("SPRUNG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIPED = os.path.join(SRC, "examples", "urdf", "biped7.urdf")

# the child: prints "ready", runs CALL until interrupted, prints one JSON line about what it saw
CHILD = textwrap.dedent("""
    import json, sys, time
    import numpy as np
    import sprung
    BIPED = sys.argv[1]
    d = sprung.load_urdf(BIPED).compile().data()
    out = {}
    print("ready", flush=True)
    try:
        CALL
        out["interrupted"] = False
    except KeyboardInterrupt:
        out["interrupted"] = True
        out["t_caught"] = time.monotonic()
        c0 = time.process_time()  # a run left going in the background would use this CPU
        time.sleep(0.5)
        out["busy"] = time.process_time() - c0
    out["time"], out["dt"] = d.time, d.model.timestep
    if d.time > 0:
        k = round(d.time / d.model.timestep)
        out["k"], out["off_grid"] = k, abs(d.time / d.model.timestep - k)
        ref = d.model.data()
        ref.step(k)  # the same steps, uninterrupted
        out["same_state"] = bool(np.array_equal(d.q, ref.q) and np.array_equal(d.qd, ref.qd))
        d.step(10)  # the data is usable (and not left "in use") after the interrupt
        out["after"] = d.time
    print(json.dumps(out), flush=True)
""")


def interrupt(call, wait=0.4):
    """run CHILD with CALL, SIGINT it `wait` s after it is ready; (seconds from the signal to the
    KeyboardInterrupt, seconds to the child's exit, its JSON)"""
    p = subprocess.Popen([sys.executable, "-c", CHILD.replace("CALL", call), BIPED], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "ready", p.stderr.read()
        time.sleep(wait)
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
        t_exit = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 0, err
    res = json.loads(out.strip().splitlines()[-1])
    return res["t_caught"] - t0 if res["interrupted"] else None, t_exit, res


def test_ctrl_c_stops_a_long_step():
    # step(10**9) of biped7 would take about 45 min; it must stop within a second of SIGINT
    caught, t_exit, r = interrupt("d.step(10**9)")
    assert r["interrupted"] and caught is not None
    assert caught < 1.0, "KeyboardInterrupt came %.3f s after SIGINT" % caught
    # at a step boundary, with the steps done kept: bit for bit the state of an uninterrupted run
    # of as many steps (independent computation: a fresh Data stepped k times)
    assert r["k"] > 0 and r["off_grid"] < 1e-6
    assert r["same_state"]
    assert r["after"] == pytest.approx(r["time"] + 10 * r["dt"], rel=1e-12)


def test_ctrl_c_stops_a_long_run_until():
    caught, _, r = interrupt("d.run_until(1e5)")
    assert r["interrupted"] and caught < 1.0 and r["same_state"]


def test_ctrl_c_stops_drop():
    # sprung.drop polls Python every 50 ms through its step hook
    caught, t_exit, r = interrupt("sprung.drop(BIPED, 0.1, duration=1e5)")
    assert r["interrupted"] and caught < 1.0
    assert r["time"] == 0  # d is not the drop's data: untouched


def test_ctrl_c_stops_walk():
    # the walk's step hook polls Python every 50 ms and stops the run: nothing goes on after the
    # KeyboardInterrupt (the process uses no CPU in the half second after it)
    caught, t_exit, r = interrupt("sprung.walk(duration=600)")
    assert r["interrupted"] and caught < 1.0
    assert r["busy"] < 0.1, "%.3f s of CPU after the interrupt: the run went on" % r["busy"]
    assert t_exit < 5.0


def test_two_threads_on_one_data():
    d = sprung.load_urdf(BIPED).compile().data()
    dt, n = d.model.timestep, 200000  # about 0.5 s of stepping
    errs = []

    def run():
        try:
            d.step(n)
        except Exception as e:  # noqa: BLE001 - reported below
            errs.append(e)

    t = threading.Thread(target=run)
    t.start()
    while d.time == 0 and t.is_alive():
        time.sleep(0.001)
    # the worker is inside step(): every call into C with this Data is refused at once
    msg = r"sprung.Data\(model 'biped7'.*step\(\) while another thread is inside a call on this Data: one Data is " \
          r"used by one thread at a time"
    with pytest.raises(RuntimeError, match=msg):
        d.step(1)
    with pytest.raises(RuntimeError, match=r"forward\(\) while another thread"):
        d.forward()
    with pytest.raises(RuntimeError, match=r"assigning Data.qfrc_applied while another thread"):
        d.qfrc_applied = 0.0
    with pytest.raises(RuntimeError, match=r"free\(\) while another thread"):
        d.free()
    t.join()
    assert not errs
    # the worker lost no step (its run: n steps exactly) and the data is free again
    assert round(d.time / dt) == n
    d.step(1)
    assert round(d.time / dt) == n + 1


def test_data_is_free_again_after_an_error():
    d = sprung.load_urdf(BIPED).compile().data()
    d.q = np.full(d.q.shape, 1e300)  # finite, but the first step overflows
    with pytest.raises(sprung.Error, match="step 1 of 5"):
        d.step(5)
    d.reset().step(3)  # not left "in use"
    assert round(d.time / d.model.timestep) == 3


def test_separate_data_in_threads_still_run_at_once():
    m = sprung.load_urdf(BIPED).compile()
    ds = [m.data() for _ in range(2)]
    ts = [threading.Thread(target=d.step, args=(2000,)) for d in ds]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(round(d.time / m.timestep) == 2000 for d in ds)
    assert np.array_equal(ds[0].q, ds[1].q)


def _soft(spec):
    """the CLI's --contact-param k=100 --contact-param c=0 on every contact of the spec"""
    from sprung._sprung import ffi, lib
    s, err = spec._ptr(), ffi.new("char[]", 512)
    for c in range(lib.spr_spec_contact_count(s)):
        params = ffi.addressof(lib.spr_spec_contact(s, c)[0], "params")
        for k, v in ((b"k", b"100"), (b"c", b"0")):
            assert lib.spr_contact_params_set(params, k, v, err, 512) == lib.SPR_OK
    return spec


def test_drop_without_touchdown_raises():
    # it touches 2 ms before the end on a soft spring (k 100 N/m, no damping): the ground force
    # stays below the analyzer's 5 % of the weight, so no touchdown was measured; a free fall of
    # 0.1 m takes sqrt(2 * 0.1 / 9.81) = 0.143 s (closed form)
    msg = "no touchdown in 0.145 s: the ground force never exceeded 5 % of the weight"
    with pytest.raises(sprung.Error, match=re.escape(msg) + r".*a free fall from there takes 0\.143 s"):
        sprung.drop(_soft(sprung.load_urdf(BIPED, root="auto")), 0.1, duration=0.145)
    cli = os.environ.get("SPRUNG_CLI")
    if cli:
        out = subprocess.run([cli, "drop", BIPED, "--height", "0.1", "--duration", "0.145", "--contact-param", "k=100",
                              "--contact-param", "c=0", "--json"], capture_output=True, text=True)
        assert out.returncode == 1 and msg in out.stderr and out.stdout == ""  # no JSON of nulls
