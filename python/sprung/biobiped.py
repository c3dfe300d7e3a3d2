"""The BioBiped drop robots (stiff, bsea, biobiped1) of the drop-test study: one call per drop,
returning the metrics under the names of `sprung drop --json` (the same text, parsed)."""
import json
import math

from ._sprung import ffi, lib

__all__ = ["drop", "critical_height", "variants"]


def variants():
    return ["stiff", "bsea", "biobiped1"]


def _backend(name):
    """The sprBackendType of 'bullet' or 'native'."""
    from . import Error
    b = ffi.new("sprBackendType*")
    if not isinstance(name, str) or lib.spr_backend_from_name(name.encode(), b) != lib.SPR_OK:
        raise Error("unknown backend %r (known: bullet, native)" % (name,))
    return b[0]


def _params(variant, height, stiffness_scale, tendon_set, overrides, backend="bullet"):
    from . import Error
    v = ffi.new("sprBioBipedVariant*")
    if lib.spr_biobiped_variant(variant.encode(), v) != lib.SPR_OK:
        raise Error("unknown BioBiped variant '%s' (%s)" % (variant, ", ".join(variants())))
    p = ffi.new("sprBioBipedParams*", lib.spr_biobiped_default(v[0]))
    p.backend = _backend(backend)
    if height is not None:
        p.height = float(height)
    p.stiffness_scale = float(stiffness_scale)
    p.tendon_set = int(tendon_set)
    for k, val in overrides.items():
        if not hasattr(p, k) or k in ("variant", "contact", "backend"):
            raise Error("drop: unknown robot parameter '%s'" % k)
        if k in _CHOICES:
            _set_choice(p, k, val)
            continue
        cur = getattr(p, k)
        if isinstance(cur, ffi.CData):  # an array field, e.g. bsea_joint_k (hip, knee, ankle)
            try:
                vals = [float(x) for x in val]
            except TypeError:
                raise Error("drop: '%s' takes %d numbers, got %r" % (k, len(cur), val)) from None
            if len(vals) != len(cur):
                raise Error("drop: '%s' takes %d numbers, got %d" % (k, len(cur), len(vals)))
            for i, x in enumerate(vals):
                cur[i] = x
        elif isinstance(cur, int):  # a count, e.g. sole_points
            if isinstance(val, bool) or int(val) != val:
                raise Error("drop: '%s' takes a whole number, got %r" % (k, val))
            setattr(p, k, int(val))
        else:
            setattr(p, k, float(val))
    return p


# the named choices of sprBioBipedParams: their C parsers and types; the segment set also fills
# the segment masses it names (spr_biobiped_segments)
_CHOICES = {"posture": ("spr_biobiped_posture", "sprBioBipedPosture*"),
            "stiction": ("spr_biobiped_stiction", "sprBioBipedStiction*"),
            "segments": ("spr_biobiped_segments_from_name", "sprBioBipedSegments*")}


def _set_choice(p, k, val):
    from . import Error
    parse, ctype = _CHOICES[k]
    out = ffi.new(ctype)
    if not isinstance(val, str) or getattr(lib, parse)(val.encode(), out) != lib.SPR_OK:
        raise Error("drop: unknown %s %r" % (k, val))
    if k == "segments":
        lib.spr_biobiped_segments(p, out[0])
    else:
        setattr(p, k, out[0])


def drop(variant="bsea", height=0.15, stiffness_scale=1.0, tendon_set=1, t_max=3.0, critical=False, backend="bullet",
         **params):
    """Drop the robot from `height` (m, lowest foot point above the ground) and measure it.
    Returns a dict with the keys of `sprung drop --json`; critical=True adds critical_height (m).
    backend: the dynamics backend, 'bullet' (default) or 'native' (`sprung drop --backend`).
    Extra keywords override fields of sprBioBipedParams: numbers (mass_scale=0.6), counts
    (sole_points=2), the per-joint b-SEA stiffnesses as a sequence (bsea_joint_k=(87, 56, 56):
    hip, knee, ankle, N m/rad) and the named choices (posture="flat", stiction="foot",
    segments="light-legs"). Ctrl-C stops the run within 50 ms (its step hook polls Python) and
    raises KeyboardInterrupt; with critical=True, the critical-height search returns control at
    once and finishes in the background."""
    from . import Error, _interruptible, _poll_begin, _poll_end
    p = _params(variant, height, stiffness_scale, tendon_set, params, backend)
    o = ffi.new("sprDropOptions*", lib.spr_drop_options_default())
    o.t_max = float(t_max)
    o.hook, user = _poll_begin()  # Ctrl-C stops the run within 50 ms
    o.user = user
    r = ffi.new("sprDropResult*")
    err = ffi.new("char[]", 1024)
    st = lib.spr_biobiped_drop(p, o, r, err, 1024)
    _poll_end()
    if st != lib.SPR_OK:
        raise Error(ffi.string(err).decode())
    hc = math.nan
    if critical:
        h = ffi.new("double*")
        if _interruptible(lib.spr_biobiped_critical_height, p, p.limit, 0.01, 2.0, 0.005, h, err, 1024) != lib.SPR_OK:
            raise Error(ffi.string(err).decode())
        hc = h[0]
    n = lib.spr_drop_json(p, r, hc, ffi.NULL, 0)
    buf = ffi.new("char[]", n + 1)
    lib.spr_drop_json(p, r, hc, buf, n + 1)
    return json.loads(ffi.string(buf).decode())


def critical_height(variant="stiff", stiffness_scale=1.0, tendon_set=1, limit=None, lo=0.01, hi=2.0, tol=0.005,
                    backend="bullet"):
    """Largest drop height (m) at which no gearbox peak exceeds `limit` (N m; default the
    robot's short-term limit), by bisection to tol; backend 'bullet' (default) or 'native'.
    Ctrl-C raises KeyboardInterrupt at once."""
    from . import Error, _interruptible
    p = _params(variant, None, stiffness_scale, tendon_set, {}, backend)
    h = ffi.new("double*")
    err = ffi.new("char[]", 1024)
    if _interruptible(lib.spr_biobiped_critical_height, p, p.limit if limit is None else float(limit), lo, hi, tol,
                      h, err, 1024) != lib.SPR_OK:
        raise Error(ffi.string(err).decode())
    return h[0]
