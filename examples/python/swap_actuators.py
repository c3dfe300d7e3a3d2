"""One robot, three actuators on its joint: the b-SEA pendulum model run with its b-SEA, with
a plain spring of the same stiffness and with a stiff geared motor, from the same start.

    python3 swap_actuators.py MODEL.urdf
"""
import sys

import numpy as np

import sprung

path = sys.argv[1]
base = sprung.load_urdf(path)
joint = [a for a in base.actuators() if a["plugin"] == "bsea"][0]["joints"][0]
k = base.param([a for a in base.actuators() if a["plugin"] == "bsea"][0]["id"], "k")
results = {}
for plugin, params in (("bsea", {}), ("spring", {"k": k}), ("stiff", {})):
    spec = sprung.load_urdf(path)
    if plugin != "bsea":
        spec.swap_actuator(joint, plugin, keep_params=plugin == "stiff", **params)
    spec.set_initial(joint, np.radians(30))
    m = spec.compile()
    d = m.data()
    jq = m.joint(joint).qadr
    qs = []
    for t in np.arange(1, 101) * 0.01:  # the same sample times whatever step each actuator needs
        d.run_until(t)
        qs.append(d.q[jq])
    results[plugin] = np.array(qs)
    e = d.energy()
    print("%-7s dt %.1e s: q(1 s) = %+.4f rad, swing range %.3f rad, ledger residual %.2e J" %
          (plugin, m.timestep, qs[-1], np.ptp(qs), e["residual"]))
assert not np.allclose(results["bsea"], results["stiff"])  # the actuators matter
