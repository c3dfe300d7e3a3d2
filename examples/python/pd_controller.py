"""A controller written in Python: a PD on one joint, computed with NumPy each step and applied
as a generalized force (data.qfrc_applied), while the rest of the robot is passive.

    python3 pd_controller.py MODEL.urdf [JOINT]
"""
import sys

import numpy as np

import sprung

path = sys.argv[1]
spec = sprung.load_urdf(path)
for a in list(reversed(spec.actuators())):  # the joints move freely but for the controller
    spec.remove_actuator(a["id"])
m = spec.compile()
joint = m.joint(sys.argv[2] if len(sys.argv) > 2 else m.joint_names[-1])
d = m.data()
kp, kd, target = 40.0, 2.0, np.radians(-20)
q, qd, tau = d.q, d.qd, d.qfrc_applied  # views: no copies inside the loop
for _ in range(5000):
    tau[joint.dadr] = kp * (target - q[joint.qadr]) - kd * qd[joint.dadr]
    d.step()
print("%s: q = %.4f rad after %.2f s (target %.4f)" % (joint.name, q[joint.qadr], d.time, target))
assert abs(q[joint.qadr] - target) < 0.1
