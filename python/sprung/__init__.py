"""sprung: simulation of legged robots with compliant actuation, from Python.

A thin layer over the C library (libsprung, libsprung_models) through a compiled CFFI module:
the state arrays are NumPy views on the C arrays (no copies), every call into C releases the
GIL, and errors arrive as sprung.Error carrying the C library's message.

Long calls stop on Ctrl-C: Data.step (and run_until) runs in slices of about 50 ms of wall time
with Python's signal check between them, sprung.drop asks Python every 50 ms, and the models'
runs (biobiped.drop, walk) are waited for in a way Ctrl-C interrupts; each raises
KeyboardInterrupt within about 50 ms. One Data is used by one thread at a time: a call on a Data
that another thread is inside raises RuntimeError (see Data).

    import sprung
    data = sprung.load_urdf("biped7.urdf").compile().data()
    data.step(1000); print(data.time, data.q)

Units are SI throughout (m, kg, s, rad, N, N m, J).
"""
import math
import os
import threading
import warnings

import numpy as np

from ._sprung import ffi, lib

# the models layer's contact presets (preset="biobiped" in a URDF) are registered with the engine
_regerr = ffi.new("char[]", 1024)
if lib.spr_models_register(_regerr, 1024) != lib.SPR_OK:
    raise ImportError("sprung: " + ffi.string(_regerr).decode())

__all__ = ["Error", "Spec", "Model", "Data", "Joint", "JointState", "load_urdf", "parse_urdf", "plugins", "plugin", "load_plugin",
           "version", "biobiped", "walk", "drop"]

_ERRSZ = 1024


class Error(Exception):
    """A sprung call failed; the message is the C library's."""


def version():
    """The version of the loaded library, e.g. '0.3.0'."""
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


# ---------------------------------------------------------------- Ctrl-C in long calls

_SLICE_SECONDS = 0.05  # wall time of one slice of Data.step: Ctrl-C waits at most about this long
_tls = threading.local()  # the exception a signal handler raised inside sprpy_py_poll, per thread


def _poll_failed(exc_type, exc, tb):
    _tls.pending = exc  # raised again by the call that ran the hook, once C has returned


@ffi.def_extern(error=1, onerror=_poll_failed)
def sprpy_py_poll():
    """Called by sprpy_poll_hook every 50 ms of a C run, with the GIL: pending signal handlers
    run as this frame starts, and an exception they raise (KeyboardInterrupt) makes it return
    the error value 1, which stops the run."""
    return 0


def _poll_begin():
    """hook and user for an sprDropAnyHook that stops the run on a signal, and the handle to
    keep alive during it"""
    _tls.pending = None
    user = ffi.new("double*", 0.0)
    return ffi.addressof(lib, "sprpy_poll_hook"), user


def _poll_end():
    exc, _tls.pending = getattr(_tls, "pending", None), None
    if exc is not None:
        raise exc


def _interruptible(fn, *args, keep=None):
    """fn(*args), a C call with no step hook to stop it (spr_biobiped_critical_height),
    made in a worker thread that the main thread waits for: the wait is where Ctrl-C raises
    KeyboardInterrupt, at once. The interrupted run goes on in the background to its own end
    (its result is dropped; args and keep, the buffers args point into, stay referenced by the
    worker until it ends). Off the main thread, which receives no signals, fn is called directly."""
    if threading.current_thread() is not threading.main_thread():
        return fn(*args)
    out = []
    t = threading.Thread(target=lambda: out.append((fn(*args), keep)[0]), name="sprung run", daemon=True)
    t.start()
    t.join()  # a lock wait: interrupted by signals (POSIX)
    return out[0]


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

    def __init__(self, ptr, source=None):
        if ptr == ffi.NULL:
            raise Error("no spec")
        self._p = ffi.gc(ptr, lib.spr_spec_free)
        self.source = source  # the file (or parse_urdf's source) it was read from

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

    def add_contact(self, link, pos=(0.0, 0.0, 0.0), radius=0.0, name=None, preset=None, **params):
        """Add a contact point (radius 0) or sphere at pos (m, link frame) on a link, with the
        force-law parameters of a registered preset or the defaults, changed by keywords named as
        spr_contact_params_set takes them: k, c, n, mu_k, mu_s, v_trans, k_t, d_t, normal
        ("kelvin_voigt", "hunt_crossley"), friction ("none", "stick_slip", "continuous",
        "coulomb"), damp_compression_only. Returns the contact id."""
        s = self._ptr()
        body = lib.spr_spec_find_body(s, _s(link))
        if body < 0:
            raise Error("add_contact: the spec has no link named '%s'" % link)
        d = ffi.new("sprContactDef*", lib.spr_contact_def_default())
        d.body = body
        try:
            d.pos = [float(v) for v in pos]
        except (TypeError, ValueError, IndexError):
            raise Error("add_contact: pos=%r: expected 3 numbers (m)" % (pos,)) from None
        d.radius = float(radius)
        if preset is not None and lib.spr_contact_preset(_s(preset), ffi.addressof(d, "params")) != lib.SPR_OK:
            known = [_str(lib.spr_contact_preset_name(i)) for i in range(lib.spr_contact_preset_count())]
            raise Error("add_contact: unknown preset '%s' (presets: %s)" % (preset, ", ".join(known) or "none"))
        err = _errbuf()
        for k, v in params.items():
            text = str(int(v)) if isinstance(v, bool) else repr(float(v)) if isinstance(v, (int, float)) else str(v)
            if lib.spr_contact_params_set(ffi.addressof(d, "params"), _s(k), _s(text), err, _ERRSZ) != lib.SPR_OK:
                raise Error("add_contact(%s=%r): %s" % (k, v, _str(err)))
        if lib.spr_contact_params_check(ffi.addressof(d, "params"), err, _ERRSZ) != lib.SPR_OK:
            raise Error("add_contact: %s" % _str(err))
        keep = ffi.new("char[]", _s(name)) if name else ffi.NULL
        d.name = keep
        c = lib.spr_spec_add_contact(s, d)
        if c < 0:
            self._fail("add_contact(%s)" % link)
        return c

    def place(self, height):
        """Put the robot at rest in its initial pose with its lowest contact point (contact
        spheres, link geoms, else the <collision> shapes) height m above the ground, by moving
        its root; every initial velocity becomes 0."""
        if lib.spr_spec_place(self._ptr(), float(height)) != lib.SPR_OK:
            self._fail("place(%r)" % (height,))
        return self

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


# load_urdf's root= names: the CLI's --root choices (None = "file")
_ROOTS = {None: lib.SPR_URDF_ROOT_FILE, "file": lib.SPR_URDF_ROOT_FILE, "auto": lib.SPR_URDF_ROOT_FLOAT_WELDED,
          "fixed": lib.SPR_ROOT_FIXED, "floating": lib.SPR_ROOT_FLOATING, "slider": lib.SPR_ROOT_SLIDER,
          "planar": lib.SPR_ROOT_PLANAR_XZ_PITCH, "planar_xz": lib.SPR_ROOT_PLANAR_XZ,
          "planar_xz_pitch": lib.SPR_ROOT_PLANAR_XZ_PITCH}
_CONTACTS = ("auto", "collision", "points", "none")


def _urdf_options(what, root, contact, package_path, fix_inertia, strict, no_meshes, allow_plugins):
    """sprUrdfOptions from keywords, and the buffers it points into (keep them while it is used)"""
    o = ffi.new("sprUrdfOptions*", lib.spr_urdf_options_default())
    if not (root is None or isinstance(root, str)) or root not in _ROOTS:
        raise Error("%s: root=%r: not one of None, %s" % (what, root, ", ".join(repr(k) for k in _ROOTS if k)))
    o.root = _ROOTS[root]
    c = ffi.new("int*")
    if not isinstance(contact, str) or lib.spr_urdf_contact_from_name(_s(contact), c) != lib.SPR_OK:
        raise Error("%s: contact=%r: not one of %s" % (what, contact, ", ".join(repr(k) for k in _CONTACTS)))
    o.contact = c[0]
    keep = None
    if package_path is not None:  # one folder, or a list of them
        dirs = [package_path] if isinstance(package_path, (str, bytes)) or hasattr(package_path, "__fspath__") \
            else list(package_path)
        keep = ffi.new("char[]", _s(":".join(str(d) for d in dirs)))
        o.package_path = keep
    o.fix_inertia, o.strict, o.no_meshes, o.allow_plugins = (int(bool(v)) for v in (fix_inertia, strict, no_meshes,
                                                                                     allow_plugins))
    return o, keep


def load_urdf(path, root=None, contact="auto", package_path=None, fix_inertia=False, strict=False, no_meshes=False,
              allow_plugins=False):
    """Read a URDF file (with sprung's extensions) into a Spec. The options are the CLI's:
    root None or "file" (the file's root joint), "auto" (floating where the file welds the robot
    to the world), "fixed", "floating", "slider", "planar" (x, z, pitch) or "planar_xz";
    contact "auto", "collision" (the links' <collision> shapes), "points" (<sprung:contact>
    only) or "none"; package_path: folders searched first for package:// meshes (a list or a
    ':'-separated string); fix_inertia repairs invalid inertias even when strict; strict refuses
    what a repair rule would mend; no_meshes reads no mesh file; allow_plugins lets the file's
    <sprung:plugin> load (and run) a shared object."""
    path = str(path)
    o, keep = _urdf_options("load_urdf", root, contact, package_path, fix_inertia, strict, no_meshes, allow_plugins)
    err = _errbuf()
    s = lib.spr_urdf_load_opt(_s(path), o, err, _ERRSZ)
    if s == ffi.NULL:
        raise Error(_str(err))
    return Spec(s, source=path)


def parse_urdf(text, source="<string>", root=None, contact="auto", package_path=None, fix_inertia=False, strict=False,
               no_meshes=False, allow_plugins=False):
    """A URDF document given as a string; the options are load_urdf's."""
    o, keep = _urdf_options("parse_urdf", root, contact, package_path, fix_inertia, strict, no_meshes, allow_plugins)
    err = _errbuf()
    b = _s(text)
    s = lib.spr_urdf_parse_opt(b, len(b), _s(source), o, err, _ERRSZ)
    if s == ffi.NULL:
        raise Error(_str(err))
    return Spec(s, source=source)


def _num(v):
    return v if math.isfinite(v) else None  # as the CLI's JSON writes it: null


def _drop_dict(model, r):
    """an sprDropAny as `sprung drop MODEL.urdf --json` prints it (cli/cmd_drop_urdf.c), parsed"""
    dr = r.drop
    out = {"model": model, "integrator": _str(lib.spr_integrator_name(r.integrator)), "mass": _num(r.mass),
           "weight": _num(r.weight), "dt": _num(r.dt), "steps": r.steps, "settled": bool(r.settled),
           "touched": bool(r.touched), "grf_rest": _num(r.grf_rest), "peak_grf": _num(r.peak_grf),
           "z_com0": _num(dr.z_com0), "z_rest": _num(dr.z_rest), "t_first_touchdown": _num(dr.t_first_touchdown),
           "t_end": _num(dr.t_end), "max_residual_rel": _num(r.max_residual_rel)}
    keys = ("t_touchdown", "t_liftoff", "energy_restitution", "hopping_height", "ground_clearance", "duty_factor",
            "flight_time", "peak_grf")
    out["bounces"] = [{k: _num(getattr(dr.bounce[i], k)) for k in keys} for i in range(dr.nbounce)]
    out["feet"] = {ffi.string(r.feet[k].name).decode(): _num(r.feet[k].peak_fz) for k in range(r.nfeet)}
    return out


_LEDGER_TOLERANCE = 0.05  # the CLI's CLI_LEDGER_TOLERANCE


def drop(model, height, duration=2.0, dt=None, integrator=None, hold=None, root="auto", contact="auto", **load):
    """Drop any robot and measure it, as `sprung drop MODEL.urdf --height H --json`: the same
    dict, number for number. model is a URDF path (loaded with root, contact and load_urdf's
    other keywords; root "auto" makes a welded robot floating) or a Spec, which is used as it is
    and changed (placed at the height, hold actuators added). height (m): the lowest contact
    point's height above the ground; duration (s); dt (s; None: the model's, else automatic);
    integrator (None: the model's); hold None (free joints), "auto" or (kp, kd) to hold the
    initial pose with joint PDs. Raises Error for a robot that never touches anything (or whose
    ground force never reaches 5 % of its weight: no touchdown) in the duration. (The
    bundled BioBiped robots are sprung.biobiped.drop(variant=..., height=...).)"""
    strict = load.get("strict", False)
    if isinstance(model, Spec):
        given = sorted(load) + [k for k, v in (("root", root), ("contact", contact)) if v != "auto"]
        if given:
            raise Error("drop: %s: load_urdf's options, but a Spec is used as it is" % ", ".join(given))
        spec, name = model, model.source or "<spec>"
    else:
        name = str(model)
        if not os.path.exists(name) and name in biobiped.variants():
            raise Error("drop: no file '%s': the bundled BioBiped is sprung.biobiped.drop(variant='%s', height=...)"
                        % (name, name))
        spec = load_urdf(name, root=root, contact=contact, **load)
    o = ffi.new("sprDropAnyOptions*", lib.spr_drop_any_options_default())
    o.height, o.duration = float(height), float(duration)
    o.dt = 0.0 if dt is None else float(dt)
    o.integrator = -1 if integrator is None else _integrator(integrator)
    if hold is not None:
        o.hold = 1
        if not (isinstance(hold, str) and hold == "auto"):
            try:
                kp, kd = (float(v) for v in hold)
            except (TypeError, ValueError):
                raise Error("drop: hold=%r: expected None, 'auto' or (kp, kd)" % (hold,)) from None
            if not (kp > 0 and math.isfinite(kp) and kd >= 0 and math.isfinite(kd)):
                raise Error("drop: hold=%r: expected (kp, kd) with kp > 0 N m/rad and kd >= 0 N m s/rad" % (hold,))
            o.hold_kp, o.hold_kd = kp, kd
    r = ffi.new("sprDropAny*")
    err = _errbuf()
    o.hook, user = _poll_begin()  # Ctrl-C stops the run within 50 ms
    o.user = user
    st = lib.spr_drop_any(spec._ptr(), o, r, err, _ERRSZ)
    _poll_end()
    if st != lib.SPR_OK:
        raise Error("%s: %s" % (name, _str(err)))
    # a run that measured nothing raises, as the CLI exits 1 (never a dict of None)
    fall = ", and a free fall from there takes %.3g s" % math.sqrt(2 * o.height * r.mass / r.weight) \
        if r.mass > 0 and r.weight > 0 else ""
    if not r.touched:
        raise Error("%s: nothing touched the ground in %.3g s (no ground force): the lowest contact point started "
                    "%.3g m above it%s; nothing to measure (a longer duration, a lower height; is it floating "
                    "(root='floating') and does it have contact (contact=...)?)" % (name, o.duration, o.height, fall))
    if not math.isfinite(r.drop.t_first_touchdown):
        raise Error("%s: no touchdown in %.3g s: the ground force never exceeded 5 %% of the weight (peak %.3g N, "
                    "weight %.3g N; the lowest contact point started %.3g m above the ground%s); nothing to measure "
                    "(a longer duration)" % (name, o.duration, r.peak_grf, r.weight, o.height, fall))
    rel = r.max_residual_rel
    if not (abs(rel) <= _LEDGER_TOLERANCE):
        msg = "energy ledger: residual is %.3g of the peak mechanical energy (more than %g)" % (rel, _LEDGER_TOLERANCE)
        if strict:
            raise Error(msg + ": the run is not accurate; reduce the time step")
        warnings.warn(msg + "; reduce the time step", RuntimeWarning, stacklevel=2)
    return _drop_dict(name, r)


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
    Quantities computed by the library (qdd, forces, poses) are read-only views.

    One Data is used by one thread at a time (the C library forbids concurrent use of one
    sprData; two threads stepping one Data would interleave their steps). Every call that goes
    into C with it (step, run_until, forward, reset, the queries, assigning an array, free)
    holds the Data's lock, and a call from a second thread while one is inside raises
    RuntimeError naming the Data, at once, rather than waiting: a second thread on the same
    Data is a bug to fix (give each thread its own model.data()), not a queue to join. Reading
    or writing the NumPy views themselves (data.q[0], data.joint(...).q) is not guarded: while
    another thread steps, they show a state at some step, possibly half written."""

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
        # "in use" by a thread (sprpy_acquire in build_ffi.py): a C flag, so step() takes it in its one C call
        object.__setattr__(self, "_flag", ffi.new("unsigned long*"))
        # the views sit in the instance's dict, so reading d.q is a plain attribute lookup
        self.__dict__.update(views)

    def __repr__(self):
        p = self.__dict__.get("_p")
        state = "freed" if p is None else "t=%.6g s" % p.time
        name = _str(self.model._p.name) if self.model._p is not None else None
        return "sprung.Data(model %r, %s, at 0x%x)" % (name, state, id(self))

    def _busy(self, what):
        raise RuntimeError("%r: %s while another thread is inside a call on this Data: one Data is used by one "
                           "thread at a time (give each thread its own model.data())" % (self, what))

    def _locked(self, what, fn, *args):
        """fn(model, data, *args) holding the Data's flag"""
        d = self._ptr()
        got = lib.sprpy_acquire(self._flag)
        if not got:
            self._busy(what + "()")
        try:
            return fn(self.model._p, d, *args)
        finally:
            if got == 1:
                lib.sprpy_release(self._flag)

    def _ptr(self):
        if self._p is None or self.model._p is None:
            raise Error("this data (or its model) was freed")
        return self._p

    def free(self):
        if self._p is not None:
            got = lib.sprpy_acquire(self._flag)
            if not got:
                self._busy("free()")
            try:
                # released by its finaliser as soon as no view (and nothing else) refers to it
                self._p = None
                for name in self._views:  # no view may outlive the C arrays
                    self.__dict__.pop(name, None)
                object.__setattr__(self, "_views", {})
            finally:
                if got == 1:
                    lib.sprpy_release(self._flag)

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
            got = lib.sprpy_acquire(self._flag)
            if not got:
                self._busy("assigning Data.%s" % name)
            try:
                dst.flags.writeable = True
                np.copyto(dst, src, casting="same_kind" if src.dtype.kind == "f" else "unsafe")
            finally:
                dst.flags.writeable = writable
                if got == 1:
                    lib.sprpy_release(self._flag)
            return
        object.__setattr__(self, name, value)

    @property
    def time(self):
        return self._ptr().time

    @property
    def error(self):
        return _str(self._ptr().error)

    def step(self, n=1):
        """Advance n steps of the model's time step (in C, with the GIL released). The steps run
        in slices of about 50 ms of wall time with Python's signal check between them, so
        Ctrl-C raises KeyboardInterrupt within about 50 ms even in step(10**9): the data is
        then at a step boundary, consistent, and keeps the steps done so far (data.time says
        how far it got; stepping on continues from there)."""
        d = self._ptr()
        n = int(n)
        if n < 0:
            raise Error("step(n): n must be >= 0, got %d" % n)
        m, flag, done = self.model._p, self._flag, 0
        try:
            while done < n:  # Python runs signal handlers here, between slices
                # takes the flag, and releases it unless it returns early (then this loop holds it)
                k = lib.sprpy_step_for(m, d, n - done, _SLICE_SECONDS, flag)
                if k < 0:
                    if k == lib.SPRPY_BUSY:
                        self._busy("step()")
                    raise Error("step %d of %d: %s" % (done - k, n, _str(d.error) or "failed"))
                done += k
        except BaseException:  # KeyboardInterrupt between slices: give the flag back if this thread holds it
            lib.sprpy_release_mine(flag)
            raise
        return self

    def run_until(self, t):
        """Step until time t (s); Ctrl-C stops it as it stops step()."""
        dt = self.model.timestep
        n = max(0, int(math.ceil((t - self.time) / dt - 1e-9)))
        return self.step(n)

    def forward(self):
        """Recompute every derived quantity after writing the state by hand."""
        _check(self._locked("forward", lib.spr_forward), "forward")
        return self

    def reset(self):
        _check(self._locked("reset", lib.spr_data_reset), "reset")
        return self

    def _query(self, status, what):
        # a failed query says why in d->error (its outputs are NaN)
        if status != lib.SPR_OK:
            raise Error("%s: %s" % (what, _str(self._ptr().error) or "failed"))

    def energy(self):
        """The energy ledger (dict of J values, see sprEnergy)."""
        e = ffi.new("sprEnergy*")
        self._query(self._locked("energy", lib.spr_energy, e), "energy")
        return {f: getattr(e, f) for f, _ in ffi.typeof("sprEnergy").fields}

    def body_pose(self, body):
        """World position (m) and rotation matrix of a body (name or id)."""
        b = self.model.body_id(body) if isinstance(body, str) else int(body)
        if not 0 <= b < self.model.nbody:
            raise Error("body id %d out of range (0..%d)" % (b, self.model.nbody - 1))
        pos, rot = ffi.new("double[3]"), ffi.new("double[9]")
        self._query(self._locked("body_pose", lib.spr_body_pose, b, pos, rot), "body_pose")
        return np.array(list(pos)), np.array(list(rot)).reshape(3, 3)

    def com(self):
        """Centre of mass (m) and its velocity (m/s)."""
        c, v = ffi.new("double[3]"), ffi.new("double[3]")
        self._query(self._locked("com", lib.spr_com, c, v), "com")
        return np.array(list(c)), np.array(list(v))

    def ground_reaction(self, body=None):
        """Ground reaction force (N, world) on one body or all, and its centre of pressure (m)."""
        b = -1 if body is None else (self.model.body_id(body) if isinstance(body, str) else int(body))
        f, c = ffi.new("double[3]"), ffi.new("double[3]")
        self._query(self._locked("ground_reaction", lib.spr_ground_reaction, b, f, c), "ground_reaction")
        return np.array(list(f)), np.array(list(c))

    def mass_matrix(self):
        """Joint-space mass matrix, armature included (nv x nv)."""
        nv = self.model.nv
        out = np.empty((nv, nv))
        _check(self._locked("mass_matrix", lib.spr_mass_matrix, ffi.cast("double*", out.ctypes.data)), "mass_matrix")
        return out

    def bias_forces(self):
        nv = self.model.nv
        out = np.empty(nv)
        _check(self._locked("bias_forces", lib.spr_bias_forces, ffi.cast("double*", out.ctypes.data)), "bias_forces")
        return out

    def inverse_dynamics(self, qdd):
        nv = self.model.nv
        a = np.ascontiguousarray(qdd, dtype=np.float64)
        if a.shape != (nv,):
            raise Error("inverse_dynamics: qdd needs shape (%d,), got %s" % (nv, a.shape))
        out = np.empty(nv)
        _check(self._locked("inverse_dynamics", lib.spr_inverse_dynamics, ffi.cast("const double*", a.ctypes.data),
                            ffi.cast("double*", out.ctypes.data)), "inverse_dynamics")
        return out

    def joint(self, name):
        """One joint's values by name, read and written through the state arrays:
        data.joint("knee").q, .qd and .tau (its entry of qfrc_applied, the generalized force
        a controller applies); a float for a 1-DOF joint, else a view of its entries."""
        return JointState(self, self.model.joint(name))

    def actuator(self, name):
        """Telemetry of one actuator (dict: tau, tau_gearbox, tau_motor, tau_elastic, energies, powers)."""
        a = self.model.actuator_id(name) if isinstance(name, str) else int(name)
        n = self.model.nact
        if not 0 <= a < n:  # the C array has nact entries: anything else reads foreign memory
            raise Error("actuator index %d is out of range (the model has %d actuators: 0 to %d)" % (a, n, n - 1))
        t = self._ptr().act[a]
        return {"tau": [t.tau[k] for k in range(lib.SPR_ACT_MAXJOINT)], "tau_gearbox": t.tau_gearbox,
                "tau_motor": t.tau_motor, "tau_elastic": t.tau_elastic, "E_elastic": t.E_elastic,
                "E_kinetic": t.E_kinetic, "P_motor": t.P_motor, "P_dissipated": t.P_dissipated}


class JointState:
    """The values of one joint in one Data (Data.joint(name)): q, qd and tau read and write the
    entries of data.q, data.qd and data.qfrc_applied at the joint's addresses."""

    _FIELDS = {"q": ("q", "qadr", "nq"), "qd": ("qd", "dadr", "nv"), "tau": ("qfrc_applied", "dadr", "nv")}

    def __init__(self, data, joint):
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "joint", joint)

    def __getattr__(self, name):
        if name not in JointState._FIELDS:
            raise AttributeError("JointState has no attribute '%s' (q, qd, tau)" % name)
        arr, adr, n = JointState._FIELDS[name]
        a, j = getattr(self.data, arr), self.joint
        i, n = getattr(j, adr), getattr(j, n)
        return float(a[i]) if n == 1 else a[i:i + n]

    def __setattr__(self, name, value):
        if name not in JointState._FIELDS:
            raise AttributeError("JointState has no attribute '%s' (q, qd, tau)" % name)
        arr, adr, n = JointState._FIELDS[name]
        j = self.joint
        i, n = getattr(j, adr), getattr(j, n)
        try:
            v = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise Error("joint '%s'.%s: needs real numbers, got %r" % (j.name, name, value)) from None
        if v.shape not in ((), (n,)):
            raise Error("joint '%s'.%s: needs %d value%s, got shape %s" % (j.name, name, n, "s"[:n != 1], v.shape))
        if not np.all(np.isfinite(v)):
            raise Error("joint '%s'.%s: values must be finite" % (j.name, name))
        getattr(self.data, arr)[i:i + n] = v

    def __repr__(self):
        return "JointState(%r, q=%r, qd=%r)" % (self.joint.name, self.q, self.qd)


from . import biobiped  # noqa: E402  (uses the classes above)
from .standard_man import walk  # noqa: E402
