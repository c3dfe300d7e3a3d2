"""sprung: simulation of legged robots with compliant actuation, from Python.

A thin layer over the C library (libsprung, libsprung_models) through a compiled CFFI module:
the state arrays are NumPy views on the C arrays (no copies), every call into C releases the
GIL, and errors arrive as sprung.Error carrying the C library's message.

    import sprung
    data = sprung.load_urdf("biped7.urdf").compile().data()
    data.step(1000); print(data.time, data.q)

Units are SI throughout (m, kg, s, rad, N, N m, J).
"""
import json
import math

import numpy as np

from ._sprung import ffi, lib

# the models layer's contact presets (preset="biobiped" in a URDF) are registered with the engine
_regerr = ffi.new("char[]", 1024)
if lib.spr_models_register(_regerr, 1024) != lib.SPR_OK:
    raise ImportError("sprung: " + ffi.string(_regerr).decode())

__all__ = ["Error", "Spec", "Model", "Data", "Joint", "load_urdf", "parse_urdf", "plugins", "plugin", "load_plugin",
           "version", "biobiped", "walk"]

_ERRSZ = 1024


class Error(Exception):
    """A sprung call failed; the message is the C library's."""


def version():
    """The version of the loaded library, e.g. '0.2.0'."""
    return ffi.string(lib.spr_version_string()).decode()


def _s(b):
    return b.encode() if isinstance(b, str) else b


def _str(p):
    return ffi.string(p).decode() if p != ffi.NULL else None


def _errbuf():
    return ffi.new("char[]", _ERRSZ)


def _check(status, what):
    if status != lib.SPR_OK:
        raise Error("%s: %s" % (what, ffi.string(lib.spr_status_string(status)).decode()))


# ---------------------------------------------------------------- plugins

def _plugin_info(p):
    params = []
    for i in range(p.nparam):
        q = p.params[i]
        params.append({"name": _str(q.name), "unit": _str(q.unit), "default": q.dflt, "min": q.min, "max": q.max,
                       "doc": _str(q.doc), "required": math.isnan(q.dflt)})
    return {"name": _str(p.name), "summary": _str(p.summary), "njoint": p.njoint, "ncoord": p.ncoord,
            "nstate": p.nstate, "params": params}


def plugins():
    """Every registered actuator plugin with its parameter table (list of dicts)."""
    return [_plugin_info(lib.spr_plugin_at(i)) for i in range(lib.spr_plugin_count())]


def plugin(name):
    """One plugin's description; Error if no plugin has that name."""
    p = lib.spr_plugin_find(_s(name))
    if p == ffi.NULL:
        raise Error("no actuator plugin named '%s' (known: %s)" % (name, ", ".join(x["name"] for x in plugins())))
    return _plugin_info(p)


def load_plugin(path):
    """Load a user's plugin shared object; returns its description."""
    out = ffi.new("const sprActuatorPlugin**")
    err = _errbuf()
    if lib.spr_plugin_load(_s(str(path)), out, err, _ERRSZ) != lib.SPR_OK:
        raise Error(_str(err))
    return _plugin_info(out[0])


# ---------------------------------------------------------------- spec

class Spec:
    """An editable description of a robot (bodies, joints, contacts, actuators)."""

    def __init__(self, ptr):
        if ptr == ffi.NULL:
            raise Error("no spec")
        self._p = ffi.gc(ptr, lib.spr_spec_free)

    def _ptr(self):
        if self._p is None:
            raise Error("this spec was freed")
        return self._p

    def free(self):
        """Release the C spec now (models compiled from it stay valid)."""
        if self._p is not None:
            p = self._p
            ffi.gc(p, None)  # cancel the finaliser, then free now
            lib.spr_spec_free(p)
            self._p = None

    def _fail(self, what):
        e = lib.spr_spec_error(self._ptr())
        raise Error("%s: %s" % (what, _str(e) or "failed"))

    def joint_names(self):
        s = self._ptr()
        return [_str(lib.spr_spec_joint(s, j).name) for j in range(lib.spr_spec_joint_count(s))]

    def _joint(self, name):
        j = lib.spr_spec_find_joint(self._ptr(), _s(name))
        if j < 0:
            raise Error("unknown joint '%s' (joints: %s)" % (name, ", ".join(self.joint_names())))
        return j

    def actuators(self):
        """The actuator instances: a list of dicts with id, plugin and joints."""
        s = self._ptr()
        out = []
        buf = ffi.new("int[2]")
        for a in range(lib.spr_spec_actuator_count(s)):
            n = lib.spr_spec_actuator_joints(s, a, buf)
            out.append({"id": a, "plugin": _str(lib.spr_spec_actuator_plugin(s, a).name),
                        "joints": [_str(lib.spr_spec_joint(s, buf[k]).name) for k in range(n)]})
        return out

    def add_actuator(self, joint, plugin, name=None, **params):
        """Add an instance of a plugin on one joint (or a tuple of two for a biarticular one),
        with parameters as keywords in the plugin's SI units. Returns the actuator id."""
        joints = (joint,) if isinstance(joint, str) else tuple(joint)
        ids = ffi.new("int[]", [self._joint(j) for j in joints])
        if lib.spr_plugin_find(_s(plugin)) == ffi.NULL:
            raise Error("no actuator plugin named '%s' (known: %s)" % (plugin, ", ".join(x["name"] for x in plugins())))
        a = lib.spr_spec_add_actuator(self._ptr(), _s(plugin), _s(name) if name else ffi.NULL, ids, len(joints))
        if a < 0:
            self._fail("add_actuator(%s on %s)" % (plugin, ", ".join(joints)))
        try:
            for k, v in params.items():
                self.set_param(a, k, v)
        except Error:
            lib.spr_spec_remove_actuator(self._ptr(), a)
            raise
        return a

    def set_param(self, actuator, param, value):
        a = self.actuator_id(actuator) if isinstance(actuator, str) else actuator
        if lib.spr_spec_set_actuator_param(self._ptr(), a, _s(param), float(value)) != lib.SPR_OK:
            self._fail("set_param(%s=%r)" % (param, value))

    def param(self, actuator, param):
        a = self.actuator_id(actuator) if isinstance(actuator, str) else actuator
        return lib.spr_spec_actuator_param(self._ptr(), a, _s(param))

    def actuator_id(self, name):
        a = lib.spr_spec_find_actuator(self._ptr(), _s(name))
        if a < 0:
            raise Error("unknown actuator '%s'" % name)
        return a

    def actuators_on(self, joint):
        """Ids of the actuators acting on a joint."""
        s, j = self._ptr(), self._joint(joint)
        out = []
        buf = ffi.new("int[2]")
        for a in range(lib.spr_spec_actuator_count(s)):
            n = lib.spr_spec_actuator_joints(s, a, buf)
            if j in (buf[k] for k in range(n)):
                out.append(a)
        return out

    def remove_actuator(self, actuator):
        a = self.actuator_id(actuator) if isinstance(actuator, str) else actuator
        if lib.spr_spec_remove_actuator(self._ptr(), a) != lib.SPR_OK:
            self._fail("remove_actuator(%r)" % (actuator,))

    def swap_actuator(self, joint, plugin, keep_params=True, **params):
        """Replace the actuator on a joint by an instance of another plugin. With keep_params,
        the old instance's parameter values carry over where the new plugin has the same name."""
        olds = self.actuators_on(joint)
        if len(olds) != 1:
            raise Error("swap_actuator: joint '%s' has %d actuators (need exactly one)" % (joint, len(olds)))
        s = self._ptr()
        old = olds[0]
        carry = {}
        if keep_params:
            op = lib.spr_spec_actuator_plugin(s, old)
            names = {p["name"] for p in plugin_(plugin)["params"]}
            for i in range(op.nparam):
                n = _str(op.params[i].name)
                if n in names:
                    v = lib.spr_spec_actuator_param(s, old, _s(n))
                    if not math.isnan(v):
                        carry[n] = v
        carry.update(params)
        self.remove_actuator(old)
        return self.add_actuator(joint, plugin, **carry)

    def set_initial(self, coord, value, velocity=False):
        if lib.spr_spec_set_initial(self._ptr(), _s(coord), 1 if velocity else 0, float(value)) != lib.SPR_OK:
            self._fail("set_initial(%s)" % coord)

    def set_timestep(self, dt, integrator=None, backend=None):
        """Time step in s (0: automatic); integrator 'euler' or 'rk4' (or another name the
        library knows); backend 'bullet' (default) or 'native'."""
        s = self._ptr()
        o = lib.spr_spec_options(s)
        o.timestep = float(dt)
        if integrator is not None:
            o.integrator = _integrator(integrator)
        if backend is not None:
            b = ffi.new("sprBackendType*")
            if lib.spr_backend_from_name(_s(backend), b) != lib.SPR_OK:
                raise Error("unknown backend '%s' (known: bullet, native)" % backend)
            o.backend = b[0]
        if lib.spr_spec_set_options(s, ffi.new("sprOptions*", o)) != lib.SPR_OK:
            self._fail("set_timestep")

    def compile(self):
        err = _errbuf()
        m = lib.spr_compile(self._ptr(), err, _ERRSZ)
        if m == ffi.NULL:
            raise Error(_str(err))
        return Model(m)


plugin_ = plugin


def _integrator(name):
    key = "SPR_INTEGRATOR_" + str(name).upper()
    if not hasattr(lib, key):
        known = sorted(k[len("SPR_INTEGRATOR_"):].lower() for k in dir(lib) if k.startswith("SPR_INTEGRATOR_"))
        raise Error("unknown integrator '%s' (known: %s)" % (name, ", ".join(known)))
    return getattr(lib, key)


def load_urdf(path):
    """Read a URDF file (with sprung's extensions) into a Spec."""
    err = _errbuf()
    s = lib.spr_urdf_load(_s(str(path)), err, _ERRSZ)
    if s == ffi.NULL:
        raise Error(_str(err))
    return Spec(s)


def parse_urdf(text, source="<string>"):
    """A URDF document given as a string."""
    err = _errbuf()
    b = _s(text)
    s = lib.spr_urdf_parse(b, len(b), _s(source), err, _ERRSZ)
    if s == ffi.NULL:
        raise Error(_str(err))
    return Spec(s)


# ---------------------------------------------------------------- model

class Joint:
    """A joint of a compiled model: its id and where its coordinates sit in q and qd."""

    def __init__(self, model, jid):
        m = model._ptr()
        self.model = model
        self.id = jid
        self.name = _str(m.jnt_name[jid])
        self.type = m.jnt_type[jid]
        self.qadr, self.dadr = m.jnt_qadr[jid], m.jnt_dadr[jid]
        self.nq, self.nv = m.jnt_nq[jid], m.jnt_nv[jid]

    def __repr__(self):
        return "Joint(%r, id=%d, qadr=%d, dadr=%d)" % (self.name, self.id, self.qadr, self.dadr)


class Model:
    """A compiled, immutable model; serves any number of Data."""

    def __init__(self, ptr):
        self._p = ffi.gc(ptr, lib.spr_model_free)
        self._datas = []

    def _ptr(self):
        if self._p is None:
            raise Error("this model was freed")
        return self._p

    def free(self):
        """Release the model: its Data are released with it, and using either raises Error. The
        memory goes as soon as no NumPy view on it is left."""
        if self._p is None:
            return
        for d in self._datas:
            dd = d()
            if dd is not None:
                dd.free()
        self._p = None  # released by its finaliser once no Data or view refers to it

    def __getattr__(self, name):
        # the sizes and options of sprModel: nq, nv, nbody, njoint, ncontact, nact, total_mass, ...
        if name.startswith("_"):
            raise AttributeError(name)
        m = self._ptr()
        try:
            v = getattr(m, name)
        except AttributeError:
            raise AttributeError("Model has no attribute '%s'" % name) from None
        if isinstance(v, (int, float)):
            return v
        raise AttributeError("Model.%s is an array or struct: use the named accessors" % name)

    @property
    def timestep(self):
        return self._ptr().opt.timestep

    def _names(self, arr, n):
        return [_str(arr[i]) for i in range(n)]

    @property
    def body_names(self):
        m = self._ptr()
        return self._names(m.body_name, m.nbody)

    @property
    def joint_names(self):
        m = self._ptr()
        return self._names(m.jnt_name, m.njoint)

    @property
    def coord_names(self):
        m = self._ptr()
        return self._names(m.q_name, m.nq)

    @property
    def dof_names(self):
        m = self._ptr()
        return self._names(m.dof_name, m.nv)

    @property
    def actuator_names(self):
        m = self._ptr()
        return self._names(m.act_name, m.nact)

    @property
    def contact_names(self):
        m = self._ptr()
        return self._names(m.con_name, m.ncontact)

    def _id(self, fn, kind, name, names):
        i = fn(self._ptr(), _s(name))
        if i < 0:
            raise Error("unknown %s '%s' (%s: %s)" % (kind, name, kind + "s", ", ".join(names)))
        return i

    def joint(self, name):
        return Joint(self, self._id(lib.spr_joint_id, "joint", name, self.joint_names))

    def body_id(self, name):
        return self._id(lib.spr_body_id, "body", name, self.body_names)

    def actuator_id(self, name):
        return self._id(lib.spr_actuator_id, "actuator", name, self.actuator_names)

    def coord_id(self, name):
        return self._id(lib.spr_coord_id, "coordinate", name, self.coord_names)

    def dof_id(self, name):
        return self._id(lib.spr_dof_id, "velocity", name, self.dof_names)

    def data(self):
        """A new run in the model's initial state."""
        err = _errbuf()
        d = lib.spr_data_new(self._ptr(), err, _ERRSZ)
        if d == ffi.NULL:
            raise Error(_str(err))
        data = Data(self, d)
        import weakref
        self._datas.append(weakref.ref(data))
        return data


# ---------------------------------------------------------------- data

class _View(np.ndarray):
    """A NumPy view on a C array that keeps the C owner alive: freeing a Model or Data from
    Python only releases the memory once no view on it is left, so a stale view never points
    at freed memory."""

    def __array_finalize__(self, obj):
        self._owner = getattr(obj, "_owner", None)


def _view(ptr, shape, writable, owner):
    n = int(np.prod(shape)) if shape else 0
    if n == 0:
        a = np.zeros(shape, dtype=np.float64).view(_View)
    else:
        a = np.frombuffer(ffi.buffer(ptr, n * 8), dtype=np.float64).reshape(shape).view(_View)
    a._owner = owner
    a.flags.writeable = writable
    return a


class Data:
    """One run's mutable state. The arrays are NumPy views on the C arrays: reading them copies
    nothing, and writing q, qd, qfrc_applied or xfrc_applied changes the state in place.
    Quantities computed by the library (qdd, forces, poses) are read-only views."""

    # name: (size attribute of sprModel, writable, trailing shape)
    _ARRAYS = {
        "q": ("nq", True, ()), "qd": ("nv", True, ()), "qdd": ("nv", False, ()),
        "x": ("nx", True, ()), "xd": ("nx", True, ()), "s": ("ns", True, ()),
        "qfrc_applied": ("nv", True, ()), "xfrc_applied": ("nbody", True, (6,)),
        "qfrc_passive": ("nv", False, ()), "qfrc_actuator": ("nv", False, ()), "qfrc_prescribed": ("nv", False, ()),
        "body_xpos": ("nbody", False, (3,)), "body_xrot": ("nbody", False, (3, 3)), "body_xcom": ("nbody", False, (3,)),
        "body_omega": ("nbody", False, (3,)), "body_vcom": ("nbody", False, (3,)),
        "con_depth": ("ncontact", False, ()), "con_point": ("ncontact", False, (3,)),
        "con_force": ("ncontact", False, (3,)), "con_fn": ("ncontact", False, ()),
    }

    def __init__(self, model, ptr):
        self.model = model  # keeps the model alive as long as the data
        self._p = ffi.gc(ptr, lib.spr_data_free)
        m = model._ptr()
        owner = (self._p, model._p)  # the views keep both C objects alive
        views = {}
        for name, (size, writable, tail) in self._ARRAYS.items():
            n = getattr(m, size)
            views[name] = _view(getattr(ptr, name), (n,) + tail, writable, owner)
        object.__setattr__(self, "_views", views)
        # the views sit in the instance's dict, so reading d.q is a plain attribute lookup
        self.__dict__.update(views)

    def _ptr(self):
        if self._p is None or self.model._p is None:
            raise Error("this data (or its model) was freed")
        return self._p

    def free(self):
        if self._p is not None:
            # released by its finaliser as soon as no view (and nothing else) refers to it
            self._p = None
            for name in self._views:  # no view may outlive the C arrays
                self.__dict__.pop(name, None)
            object.__setattr__(self, "_views", {})

    def __getattr__(self, name):  # only reached when the views are gone
        if name in Data._ARRAYS:
            raise Error("this data (or its model) was freed")
        raise AttributeError("Data has no attribute '%s'" % name)

    def __setattr__(self, name, value):
        if name in Data._ARRAYS:
            self._ptr()
            size, writable, tail = Data._ARRAYS[name]
            if not writable:
                raise Error("Data.%s is computed by sprung and read-only" % name)
            dst = self._views[name]
            try:
                src = np.asarray(value)
            except Exception as e:  # noqa: BLE001 - anything NumPy cannot read
                raise Error("Data.%s: cannot read %r as an array (%s)" % (name, value, e)) from None
            if src.dtype.kind not in "fiub":
                raise Error("Data.%s: needs real numbers, got dtype %s" % (name, src.dtype))
            if src.shape != dst.shape and not (src.ndim == 0):
                raise Error("Data.%s: needs shape %s (the model's %s), got %s" % (name, dst.shape, size, src.shape))
            if not np.all(np.isfinite(src)):
                raise Error("Data.%s: values must be finite" % name)
            dst.flags.writeable = True
            try:
                np.copyto(dst, src, casting="same_kind" if src.dtype.kind == "f" else "unsafe")
            finally:
                dst.flags.writeable = writable
            return
        object.__setattr__(self, name, value)

    @property
    def time(self):
        return self._ptr().time

    @property
    def error(self):
        return _str(self._ptr().error)

    def step(self, n=1):
        """Advance n steps of the model's time step (in C, with the GIL released)."""
        d = self._ptr()
        n = int(n)
        if n < 0:
            raise Error("step(n): n must be >= 0, got %d" % n)
        done = lib.sprpy_step_n(self.model._ptr(), d, n)
        if done < 0:
            raise Error("step %d of %d: %s" % (-done, n, _str(d.error) or "failed"))
        return self

    def run_until(self, t):
        """Step until time t (s)."""
        dt = self.model.timestep
        n = max(0, int(math.ceil((t - self.time) / dt - 1e-9)))
        return self.step(n)

    def forward(self):
        """Recompute every derived quantity after writing the state by hand."""
        _check(lib.spr_forward(self.model._ptr(), self._ptr()), "forward")
        return self

    def reset(self):
        _check(lib.spr_data_reset(self.model._ptr(), self._ptr()), "reset")
        return self

    def _query(self, status, what):
        # a failed query says why in d->error (its outputs are NaN)
        if status != lib.SPR_OK:
            raise Error("%s: %s" % (what, _str(self._ptr().error) or "failed"))

    def energy(self):
        """The energy ledger (dict of J values, see sprEnergy)."""
        e = ffi.new("sprEnergy*")
        self._query(lib.spr_energy(self.model._ptr(), self._ptr(), e), "energy")
        return {f: getattr(e, f) for f, _ in ffi.typeof("sprEnergy").fields}

    def body_pose(self, body):
        """World position (m) and rotation matrix of a body (name or id)."""
        b = self.model.body_id(body) if isinstance(body, str) else int(body)
        if not 0 <= b < self.model.nbody:
            raise Error("body id %d out of range (0..%d)" % (b, self.model.nbody - 1))
        pos, rot = ffi.new("double[3]"), ffi.new("double[9]")
        self._query(lib.spr_body_pose(self.model._ptr(), self._ptr(), b, pos, rot), "body_pose")
        return np.array(list(pos)), np.array(list(rot)).reshape(3, 3)

    def com(self):
        """Centre of mass (m) and its velocity (m/s)."""
        c, v = ffi.new("double[3]"), ffi.new("double[3]")
        self._query(lib.spr_com(self.model._ptr(), self._ptr(), c, v), "com")
        return np.array(list(c)), np.array(list(v))

    def ground_reaction(self, body=None):
        """Ground reaction force (N, world) on one body or all, and its centre of pressure (m)."""
        b = -1 if body is None else (self.model.body_id(body) if isinstance(body, str) else int(body))
        f, c = ffi.new("double[3]"), ffi.new("double[3]")
        self._query(lib.spr_ground_reaction(self.model._ptr(), self._ptr(), b, f, c), "ground_reaction")
        return np.array(list(f)), np.array(list(c))

    def mass_matrix(self):
        """Joint-space mass matrix, armature included (nv x nv)."""
        nv = self.model.nv
        out = np.empty((nv, nv))
        _check(lib.spr_mass_matrix(self.model._ptr(), self._ptr(), ffi.cast("double*", out.ctypes.data)), "mass_matrix")
        return out

    def bias_forces(self):
        nv = self.model.nv
        out = np.empty(nv)
        _check(lib.spr_bias_forces(self.model._ptr(), self._ptr(), ffi.cast("double*", out.ctypes.data)), "bias_forces")
        return out

    def inverse_dynamics(self, qdd):
        nv = self.model.nv
        a = np.ascontiguousarray(qdd, dtype=np.float64)
        if a.shape != (nv,):
            raise Error("inverse_dynamics: qdd needs shape (%d,), got %s" % (nv, a.shape))
        out = np.empty(nv)
        _check(lib.spr_inverse_dynamics(self.model._ptr(), self._ptr(), ffi.cast("const double*", a.ctypes.data),
                                        ffi.cast("double*", out.ctypes.data)), "inverse_dynamics")
        return out

    def actuator(self, name):
        """Telemetry of one actuator (dict: tau, tau_gearbox, tau_motor, tau_elastic, energies, powers)."""
        a = self.model.actuator_id(name) if isinstance(name, str) else int(name)
        t = self._ptr().act[a]
        return {"tau": [t.tau[k] for k in range(lib.SPR_ACT_MAXJOINT)], "tau_gearbox": t.tau_gearbox,
                "tau_motor": t.tau_motor, "tau_elastic": t.tau_elastic, "E_elastic": t.E_elastic,
                "E_kinetic": t.E_kinetic, "P_motor": t.P_motor, "P_dissipated": t.P_dissipated}


from . import biobiped  # noqa: E402  (uses the classes above)
from .standard_man import walk  # noqa: E402
