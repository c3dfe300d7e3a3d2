"""The BioBiped drop robots (stiff, bsea, biobiped1) of the drop-test study: one call per drop,
returning the metrics under the names of `sprung drop --json` (the same text, parsed)."""
import json
import math

from ._sprung import ffi, lib

__all__ = ["drop", "critical_height", "variants"]


def variants():
    return ["stiff", "bsea", "biobiped1"]


def _params(variant, height, stiffness_scale, tendon_set, overrides):
    from . import Error
    v = ffi.new("sprBioBipedVariant*")
    if lib.spr_biobiped_variant(variant.encode(), v) != lib.SPR_OK:
        raise Error("unknown BioBiped variant '%s' (%s)" % (variant, ", ".join(variants())))
    p = ffi.new("sprBioBipedParams*", lib.spr_biobiped_default(v[0]))
    if height is not None:
        p.height = float(height)
    p.stiffness_scale = float(stiffness_scale)
    p.tendon_set = int(tendon_set)
    for k, val in overrides.items():
        if not hasattr(p, k) or k in ("variant", "contact"):
            raise Error("drop: unknown robot parameter '%s'" % k)
        setattr(p, k, float(val))
    return p


def drop(variant="bsea", height=0.15, stiffness_scale=1.0, tendon_set=1, t_max=3.0, critical=False, **params):
    """Drop the robot from `height` (m, lowest foot point above the ground) and measure it.
    Returns a dict with the keys of `sprung drop --json`; critical=True adds critical_height (m).
    Extra keywords override fields of sprBioBipedParams (e.g. mass_scale=0.6)."""
    from . import Error
    p = _params(variant, height, stiffness_scale, tendon_set, params)
    o = ffi.new("sprDropOptions*", lib.spr_drop_options_default())
    o.t_max = float(t_max)
    r = ffi.new("sprDropResult*")
    err = ffi.new("char[]", 1024)
    if lib.spr_biobiped_drop(p, o, r, err, 1024) != lib.SPR_OK:
        raise Error(ffi.string(err).decode())
    hc = math.nan
    if critical:
        h = ffi.new("double*")
        if lib.spr_biobiped_critical_height(p, p.limit, 0.01, 2.0, 0.005, h, err, 1024) != lib.SPR_OK:
            raise Error(ffi.string(err).decode())
        hc = h[0]
    n = lib.spr_drop_json(p, r, hc, ffi.NULL, 0)
    buf = ffi.new("char[]", n + 1)
    lib.spr_drop_json(p, r, hc, buf, n + 1)
    return json.loads(ffi.string(buf).decode())


def critical_height(variant="stiff", stiffness_scale=1.0, tendon_set=1, limit=None, lo=0.01, hi=2.0, tol=0.005):
    """Largest drop height (m) at which no gearbox peak exceeds `limit` (N m; default the
    robot's short-term limit), by bisection to tol."""
    from . import Error
    p = _params(variant, None, stiffness_scale, tendon_set, {})
    h = ffi.new("double*")
    err = ffi.new("char[]", 1024)
    if lib.spr_biobiped_critical_height(p, p.limit if limit is None else float(limit), lo, hi, tol, h, err,
                                        1024) != lib.SPR_OK:
        raise Error(ffi.string(err).decode())
    return h[0]
