"""The 70 kg standard man walking or running with a compliant hip, knee or ankle: one call per
run, returning the metrics under the names of `sprung walk --json`."""
import json

from ._sprung import ffi, lib

__all__ = ["walk"]


def walk(gait="walk", model="I", mode="motion", compliance="none", stiffness="Kc", duration=10.0, damping=None,
         segments="winter", dt=None, data_dir=None, backend="bullet"):
    """Run the standard man and measure it (dict with the keys of `sprung walk --json`);
    backend: the dynamics backend, 'bullet' (default) or 'native' (`sprung walk --backend`).
    Ctrl-C stops the run within 50 ms (its step hook polls Python) and raises KeyboardInterrupt."""
    from . import Error, _poll_begin, _poll_end
    from .biobiped import _backend
    p = ffi.new("sprStandardManParams*", lib.spr_standard_man_default())
    p.backend = _backend(backend)
    err = ffi.new("char[]", 1024)
    g = ffi.new("sprGait*")
    if lib.spr_gait_from_name(gait.encode(), g) != lib.SPR_OK:
        raise Error("unknown gait '%s' (walk, run)" % gait)
    p.gait = g[0]
    for text, fn, field, what in ((model, lib.spr_sm_model_from_name, "model", "model (I, II)"),
                                  (mode, lib.spr_sm_drive_from_name, "drive", "mode (motion, torque)"),
                                  (compliance, lib.spr_sm_joint_from_name, "compliance", "compliance (hip, knee, ankle, none)"),
                                  (segments, lib.spr_sm_segments_from_name, "segments", "segments (winter, deleva)")):
        out = ffi.new("int*")
        if fn(str(text).encode(), ffi.cast(ffi.typeof(fn).args[1], out)) != lib.SPR_OK:
            raise Error("unknown %s: '%s'" % (what, text))
        setattr(p, field, out[0])
    if p.compliance != lib.SPR_SM_NONE:
        k = ffi.new("double*")
        if lib.spr_sm_stiffness_parse(str(stiffness).encode(), k, err, 1024) != lib.SPR_OK:
            raise Error(ffi.string(err).decode())
        p.stiffness = k[0]
    if damping is not None:
        p.damping = float(damping)
    if dt is not None:
        p.timestep = float(dt)
    keep = None
    if data_dir is not None:
        keep = ffi.new("char[]", str(data_dir).encode())
        p.data_dir = keep
    o = ffi.new("sprWalkOptions*", lib.spr_walk_options_default())
    o.duration = float(duration)
    o.hook, user = _poll_begin()  # Ctrl-C stops the run within 50 ms
    o.user = user
    r = ffi.new("sprWalkResult*")
    st = lib.spr_standard_man_walk(p, o, r, err, 1024)
    _poll_end()
    if st != lib.SPR_OK:
        raise Error(ffi.string(err).decode())
    n = lib.spr_walk_json(p, r, ffi.NULL, 0)
    buf = ffi.new("char[]", n + 1)
    lib.spr_walk_json(p, r, buf, n + 1)
    del keep
    return json.loads(ffi.string(buf).decode())
