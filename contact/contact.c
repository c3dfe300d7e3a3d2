/* sprung — contact/contact.c: compliant ground contact (see include/sprung/contact.h).
 *
 * Each element is a point or sphere on a body against the ground plane. Per evaluation:
 * penetration d and its rate from the body's true spatial velocity at the contact point, a
 * normal force clamped at zero, and a friction force; the total is applied at the contact
 * point (force at the COM plus the moment arm's torque). The stick-slip law keeps a mode and
 * an anchor per element in the data; its transitions happen once per step, at the step's end.
 *
 * Ledger: every element reports its stored energy (normal spring k d^(n+1)/(n+1), stiction
 * spring k_t |anchor offset|^2 / 2) and its dissipation rate D = absorbed power - dE/dt, which
 * is non-negative for all laws; energy released when a stiction spring lets go is dissipation. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_priv.h"
#include "sprung/units.h"
#include "mathx.h"

enum { QUAD_D_GROUND = 4 };

sprContactParams spr_contact_params_default(void) {
  sprContactParams p;
  memset(&p, 0, sizeof p);
  p.normal = SPR_NORMAL_KELVIN_VOIGT;
  p.k = 1e4;
  p.c = 100;
  p.n = 1.0;
  p.friction = SPR_FRICTION_NONE;
  p.mu_k = 0.6;
  p.mu_s = 0.8;
  p.v_trans = 0.01;
  p.k_t = 1e4;
  p.d_t = 40;
  return p;
}

sprContactDef spr_contact_def_default(void) {
  sprContactDef c;
  memset(&c, 0, sizeof c);
  c.body = SPR_NONE;
  c.params = spr_contact_params_default();
  return c;
}

sprGroundDef spr_ground_def_default(void) {
  sprGroundDef g;
  memset(&g, 0, sizeof g);
  g.normal[2] = 1.0;
  return g;
}

sprGroundDef spr_ground_def_slope(double angle) {
  sprGroundDef g = spr_ground_def_default();
  // rising towards +x: the normal leans back by the slope angle
  g.normal[0] = -sin(angle);
  g.normal[2] = cos(angle);
  return g;
}

// ---------------------------------------------------------------- named presets
// A registry of named parameter sets, read by the URDF loader's preset="..." attribute. The
// engine registers none: a robot's numbers belong to the layer that knows the robot
// (libsprung_models registers its sets in spr_models_register()).
enum { MAX_PRESETS = 64, PRESET_NAME = 64 };
static struct {
  char name[PRESET_NAME];
  sprContactParams p;
} g_presets[MAX_PRESETS];
static int g_npresets = 0;
static pthread_mutex_t g_preset_lock = PTHREAD_MUTEX_INITIALIZER;

static int preset_name_ok(const char* s) {
  if (!s || !s[0] || strlen(s) >= PRESET_NAME) return 0;
  for (const char* c = s; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_' || *c == '-'))
      return 0;
  return 1;
}

// field by field: the struct has padding
static int params_equal(const sprContactParams* a, const sprContactParams* b) {
  return a->normal == b->normal && a->k == b->k && a->c == b->c && a->n == b->n &&
         a->damp_compression_only == b->damp_compression_only && a->friction == b->friction && a->mu_k == b->mu_k &&
         a->mu_s == b->mu_s && a->v_trans == b->v_trans && a->k_t == b->k_t && a->d_t == b->d_t;
}

sprStatus spr_contact_preset_register(const char* name, const sprContactParams* params, char* err, size_t errsz) {
  if (!preset_name_ok(name)) {
    spr__err(err, errsz,
             "contact preset name '%s' is empty, longer than %d characters or has characters other than "
             "letters, digits, '_' and '-'",
             name ? name : "(null)", PRESET_NAME - 1);
    return SPR_ERR_INVALID;
  }
  char msg[256];
  if (spr_contact_params_check(params, msg, sizeof msg) != SPR_OK) {
    spr__err(err, errsz, "contact preset '%s': %s", name, msg);
    return SPR_ERR_INVALID;
  }
  sprStatus st = SPR_OK;
  pthread_mutex_lock(&g_preset_lock);
  int i = 0;
  while (i < g_npresets && strcmp(g_presets[i].name, name) != 0) i++;
  if (i < g_npresets) {
    // the same set again is harmless (registration may run more than once); another set is not
    if (!params_equal(&g_presets[i].p, params)) {
      spr__err(err, errsz, "a different contact preset named '%s' is already registered", name);
      st = SPR_ERR_INVALID;
    }
  } else if (g_npresets == MAX_PRESETS) {
    spr__err(err, errsz, "too many contact presets (%d)", MAX_PRESETS);
    st = SPR_ERR_INVALID;
  } else {
    snprintf(g_presets[i].name, PRESET_NAME, "%s", name);
    g_presets[i].p = *params;
    g_npresets++;
  }
  pthread_mutex_unlock(&g_preset_lock);
  return st;
}

sprStatus spr_contact_preset(const char* name, sprContactParams* out) {
  if (!name || !out) return SPR_ERR_INVALID;
  sprStatus st = SPR_ERR_INVALID;
  pthread_mutex_lock(&g_preset_lock);
  for (int i = 0; i < g_npresets; i++)
    if (strcmp(g_presets[i].name, name) == 0) {
      *out = g_presets[i].p;
      st = SPR_OK;
      break;
    }
  pthread_mutex_unlock(&g_preset_lock);
  return st;
}

int spr_contact_preset_count(void) {
  pthread_mutex_lock(&g_preset_lock);
  int n = g_npresets;
  pthread_mutex_unlock(&g_preset_lock);
  return n;
}

const char* spr_contact_preset_name(int i) {
  pthread_mutex_lock(&g_preset_lock);
  const char* s = i >= 0 && i < g_npresets ? g_presets[i].name : NULL;
  pthread_mutex_unlock(&g_preset_lock);
  return s; // entries are never removed, so the name stays valid
}

sprStatus spr_contact_params_check(const sprContactParams* p, char* err, size_t errsz) {
  if (!p) {
    spr__err(err, errsz, "contact parameters are NULL");
    return SPR_ERR_INVALID;
  }
#define REQ(cond, ...) \
  do { \
    if (!(cond)) { \
      spr__err(err, errsz, __VA_ARGS__); \
      return SPR_ERR_INVALID; \
    } \
  } while (0)
  REQ(p->normal == SPR_NORMAL_KELVIN_VOIGT || p->normal == SPR_NORMAL_HUNT_CROSSLEY, "unknown normal law %d",
      (int)p->normal);
  REQ(p->friction >= SPR_FRICTION_NONE && p->friction <= SPR_FRICTION_COULOMB, "unknown friction law %d",
      (int)p->friction);
  REQ(isfinite(p->k) && p->k > 0, "stiffness k must be positive (got %g)", p->k);
  REQ(isfinite(p->c) && p->c >= 0, "damping c must not be negative (got %g)", p->c);
  REQ(isfinite(p->n) && p->n >= 1, "exponent n must be >= 1 (got %g)", p->n);
  if (p->friction != SPR_FRICTION_NONE) {
    REQ(isfinite(p->mu_k) && p->mu_k >= 0, "kinetic friction coefficient mu_k must not be negative (got %g)", p->mu_k);
    REQ(isfinite(p->v_trans) && p->v_trans > 0, "transition velocity v_trans must be positive (got %g m/s)",
        p->v_trans);
  }
  if (p->friction == SPR_FRICTION_STICK_SLIP || p->friction == SPR_FRICTION_CONTINUOUS)
    REQ(isfinite(p->mu_s) && p->mu_s >= p->mu_k, "static friction coefficient mu_s (%g) must be >= mu_k (%g)", p->mu_s,
        p->mu_k);
  if (p->friction == SPR_FRICTION_STICK_SLIP) {
    REQ(isfinite(p->k_t) && p->k_t > 0, "stiction stiffness k_t must be positive (got %g)", p->k_t);
    REQ(isfinite(p->d_t) && p->d_t >= 0, "stiction damping d_t must not be negative (got %g)", p->d_t);
  }
#undef REQ
  return SPR_OK;
}

sprStatus spr_contact_params_set(sprContactParams* p, const char* key, const char* value, char* err, size_t errsz) {
  if (!p || !key || !value)
    return spr__fail(err, errsz, SPR_ERR_INVALID, "spr_contact_params_set: %s is NULL",
                     !p     ? "params"
                     : !key ? "key"
                            : "value");
  if (strcmp(key, "normal") == 0) {
    if (strcmp(value, "kelvin_voigt") == 0)
      p->normal = SPR_NORMAL_KELVIN_VOIGT;
    else if (strcmp(value, "hunt_crossley") == 0)
      p->normal = SPR_NORMAL_HUNT_CROSSLEY;
    else {
      spr__err(err, errsz, "contact parameter 'normal': unknown law '%s' (kelvin_voigt, hunt_crossley)", value);
      return SPR_ERR_INVALID;
    }
    return SPR_OK;
  }
  if (strcmp(key, "friction") == 0) {
    if (strcmp(value, "none") == 0)
      p->friction = SPR_FRICTION_NONE;
    else if (strcmp(value, "stick_slip") == 0)
      p->friction = SPR_FRICTION_STICK_SLIP;
    else if (strcmp(value, "continuous") == 0)
      p->friction = SPR_FRICTION_CONTINUOUS;
    else if (strcmp(value, "coulomb") == 0)
      p->friction = SPR_FRICTION_COULOMB;
    else {
      spr__err(err, errsz, "contact parameter 'friction': unknown law '%s' (none, stick_slip, continuous, coulomb)",
               value);
      return SPR_ERR_INVALID;
    }
    return SPR_OK;
  }
  // numbers may carry a unit where one fits (units.h): k and k_t in N/mm, v_trans in m/s
  struct {
    const char* name;
    double* field;
    const char* unit;
  } f[] = {
      {"k", &p->k, "N/m"},
      {"c", &p->c, ""},
      {"lambda", &p->c, ""},
      {"n", &p->n, ""},
      {"mu_k", &p->mu_k, ""},
      {"mu_s", &p->mu_s, ""},
      {"v_trans", &p->v_trans, "m/s"},
      {"k_t", &p->k_t, "N/m"},
      {"d_t", &p->d_t, ""},
      {"damp_compression_only", NULL, ""},
  };
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    if (strcmp(key, f[i].name) != 0) continue;
    double v;
    char msg[160];
    if (spr_parse_quantity(value, f[i].unit, &v, msg, sizeof msg) != SPR_OK) {
      spr__err(err, errsz, "contact parameter '%s': %s", key, msg);
      return SPR_ERR_INVALID;
    }
    if (f[i].field)
      *f[i].field = v;
    else
      p->damp_compression_only = v != 0;
    return SPR_OK;
  }
  spr__err(err, errsz,
           "unknown contact parameter '%s' (normal, friction, k, c, n, mu_k, mu_s, v_trans, k_t, d_t, "
           "damp_compression_only)",
           key);
  return SPR_ERR_INVALID;
}

// ---------------------------------------------------------------- evaluation

void spr__contact_reset(const sprModel* m, sprData* d) {
  memset(d->con_mode, 0, (size_t)m->ncontact * sizeof(int));
  memset(d->priv->con_anchor, 0, (size_t)3 * m->ncontact * sizeof(double));
  memset(d->priv->con_vt, 0, (size_t)3 * m->ncontact * sizeof(double));
}

// Whether the slip velocity came within v_trans of zero during the interval since the last mode
// update, read as a straight line from v0 to v1: a reversal passes through zero between two
// updates, and the stick-slip law sticks there, however briefly |v_t| < v_trans lasted (at an
// impact the slip reverses at thousands of m/s^2, through the 1 mm/s window in under a
// microsecond: a fixed step that only looks at its ends slides on past it)
static int slip_passed_zero(const double* v0, const double* v1, double v_trans) {
  double e[3], c[3];
  v3_sub(e, v1, v0);
  const double ee = v3_dot(e, e);
  double s = ee > 0 ? -v3_dot(v0, e) / ee : 1.0;
  s = s < 0 ? 0 : s > 1 ? 1 : s;
  v3_copy(c, v0);
  v3_addscl(c, e, s);
  return v3_norm(c) < v_trans;
}

// continuous stick-slip friction coefficient (Simscape CFL lookup table)
static double mu_continuous(const sprContactParams* p, double v) {
  double vt = p->v_trans;
  if (v < vt) return p->mu_s * v / vt;
  if (v < 1.5 * vt) return p->mu_s - (v - vt) * (p->mu_s - p->mu_k) / (0.5 * vt);
  return p->mu_k;
}

// tangential part of a vector
static void tangential(double* o, const double* v, const double* n) {
  double vn = v3_dot(v, n);
  o[0] = v[0] - vn * n[0];
  o[1] = v[1] - vn * n[1];
  o[2] = v[2] - vn * n[2];
}

// the stiction spring's stored energy, lost when an element breaks away or lifts off
static double stiction_energy(const sprContactParams* p, const double* pc, const double* anchor, const double* n) {
  double t[3], off[3];
  v3_sub(t, pc, anchor);
  tangential(off, t, n);
  return 0.5 * p->k_t * v3_dot(off, off);
}

// The force laws of one contact (shared by the plane fast path and the geometry module, so the
// two give identical results): penetration depth > 0, unit normal n (towards the body), pc the
// body's material point at the contact and v its velocity relative to the other side. Mode and
// anchor are read, and written when update_modes (stick-slip) or always (the memoryless laws).
void spr__contact_law(const sprContactParams* p, double depth, const double* n, const double* pc, const double* v,
                      int* mode_io, double* anchor, double* vt_last, int update_modes, sprRates* r, double* quad_ground,
                      double* F, double* fn_out) {
  double t[3], vt[3];
  const double vn = v3_dot(v, n);
  tangential(vt, v, n);
  const double vts = v3_norm(vt);

  // normal force, clamped so the ground never pulls
  const double dd = -vn;
  const int hc = p->normal == SPR_NORMAL_HUNT_CROSSLEY;
  const double dn = hc && p->n != 1.0 ? pow(depth, p->n) : depth;
  const double kel = p->k * dn;
  double damp;
  if (hc)
    damp = p->c * dn * dd;
  else
    damp = p->c * (p->damp_compression_only && dd < 0 ? 0.0 : dd);
  double fn = kel + damp;
  if (fn < 0) fn = 0;
  // stored energy: integral of k d^n, i.e. k d^(n+1) / (n+1)
  r->E_ground += hc && p->n != 1.0 ? p->k * dn * depth / (p->n + 1) : 0.5 * p->k * depth * depth;
  r->D_ground += (fn - kel) * dd;
  v3_scale(F, n, fn);
  *fn_out = fn;

  // friction
  double ft[3] = {0, 0, 0};
  switch (p->friction) {
    case SPR_FRICTION_NONE: *mode_io = SPR_CONTACT_SLIP; break;
    case SPR_FRICTION_STICK_SLIP: {
      int mode = *mode_io;
      if (update_modes) {
        if (mode == SPR_CONTACT_NONE) {
          mode = vts < p->v_trans ? SPR_CONTACT_STICK : SPR_CONTACT_SLIP;
        } else if (mode == SPR_CONTACT_SLIP && slip_passed_zero(vt_last, vt, p->v_trans)) {
          mode = SPR_CONTACT_STICK;
        }
        if (mode == SPR_CONTACT_STICK && *mode_io != SPR_CONTACT_STICK) v3_copy(anchor, pc);
        v3_copy(vt_last, vt);
      } else if (mode == SPR_CONTACT_NONE) {
        // a contact found between transitions slides until the step's end decides
        mode = SPR_CONTACT_SLIP;
      }
      double off[3] = {0, 0, 0};
      if (mode == SPR_CONTACT_STICK) {
        v3_sub(t, pc, anchor);
        tangential(off, t, n);
        for (int k = 0; k < 3; k++) ft[k] = -p->k_t * off[k] - p->d_t * vt[k];
        if (update_modes && v3_norm(ft) > p->mu_s * fn) {
          // break away: the stored stiction energy is lost
          *quad_ground += stiction_energy(p, pc, anchor, n);
          mode = SPR_CONTACT_SLIP;
        }
      }
      if (mode == SPR_CONTACT_STICK) {
        r->E_ground += 0.5 * p->k_t * v3_dot(off, off);
        r->D_ground += p->d_t * vts * vts;
      } else if (vts > 0) {
        v3_scale(ft, vt, -p->mu_k * fn / vts);
        r->D_ground += p->mu_k * fn * vts;
      } else {
        v3_set(ft, 0, 0, 0);
      }
      if (update_modes) *mode_io = mode;
      break;
    }
    case SPR_FRICTION_CONTINUOUS:
    case SPR_FRICTION_COULOMB: {
      double mu = p->friction == SPR_FRICTION_CONTINUOUS ? mu_continuous(p, vts) : p->mu_k * tanh(vts / p->v_trans);
      if (vts > 0) v3_scale(ft, vt, -mu * fn / vts);
      r->D_ground += mu * fn * vts;
      *mode_io = vts < p->v_trans ? SPR_CONTACT_STICK : SPR_CONTACT_SLIP;
      break;
    }
  }
  v3_add(F, F, ft);
}

// Plane contact c at the evaluated poses: its sphere centre, the body's material point touching
// the plane (pc) and, when v is given, that point's arm from the body's COM and its velocity
void spr__contact_point(const sprModel* m, const sprData* d, int c, double* centre, double* pc, double* arm,
                        double* v) {
  const int b = m->con_body[c];
  double t[3];
  m3_mulv(t, d->body_xrot + 9 * b, m->con_pos + 3 * c);
  v3_add(centre, d->body_xpos + 3 * b, t);
  v3_copy(pc, centre);
  v3_addscl(pc, m->ground.normal, -m->con_radius[c]);
  if (!v) return;
  v3_sub(arm, pc, d->body_xcom + 3 * b);
  v3_cross(t, d->body_omega + 3 * b, arm);
  v3_add(v, d->body_vcom + 3 * b, t);
}

int spr__contact_compute(const sprModel* m, sprData* d, sprRates* r, int update_modes) {
  // a geometry model: every element and geom goes through ODE's collision (contact/collision.c)
  if (m->priv->cgeom) return spr__geom_compute(m, d, r, update_modes);
  const double* n = m->ground.normal;
  const double h = m->ground.height;
  for (int c = 0; c < m->ncontact; c++) {
    const sprContactParams* p = &m->con_params[c];
    const int b = m->con_body[c];
    double centre[3], pc[3], arm[3], v[3], t[3];
    // the body's material point touching the plane (its velocity only matters in contact)
    spr__contact_point(m, d, c, centre, pc, NULL, NULL);
    const double dist = v3_dot(centre, n) - h;
    const double depth = m->con_radius[c] - dist;
    double* anchor = d->priv->con_anchor + 3 * c;
    double* F = d->con_force + 3 * c;
    d->con_depth[c] = depth;
    v3_copy(d->con_point + 3 * c, centre);
    v3_addscl(d->con_point + 3 * c, n, -dist);
    v3_set(F, 0, 0, 0);
    d->con_fn[c] = 0;

    if (depth <= 0) {
      // lift-off releases the stiction spring
      if (update_modes && d->con_mode[c] == SPR_CONTACT_STICK && p->friction == SPR_FRICTION_STICK_SLIP)
        d->priv->quad[QUAD_D_GROUND] += stiction_energy(p, pc, anchor, n);
      if (update_modes || p->friction != SPR_FRICTION_STICK_SLIP) d->con_mode[c] = SPR_CONTACT_NONE;
      continue;
    }

    // the contact point's true velocity
    spr__contact_point(m, d, c, centre, pc, arm, v);
    spr__contact_law(p, depth, n, pc, v, &d->con_mode[c], anchor, d->priv->con_vt + 3 * c, update_modes, r,
                     &d->priv->quad[QUAD_D_GROUND], F, &d->con_fn[c]);

    // apply at the contact point: force at the COM plus its moment
    double* w = d->priv->xfrc + 6 * b;
    v3_add(w, w, F);
    v3_cross(t, arm, F);
    v3_add(w + 3, w + 3, t);
  }
  return 0;
}

// The stick-slip transition of plane contact c at an event its switching function located
// (contact/contact_switch.c), for the rootfinder's boundary case: it returns the state where the
// function is zero, where the law's strict inequalities (|f_t| > mu_s F_n, |v_t| < v_trans) still
// keep the old mode. Left there, the solver would restart on the zero, take the function's sign
// just after it as its reference, and never see the crossing: a foot would stay stuck with a
// stiction force above mu_s F_n (or slide on below v_trans) until it left the ground. Returns 1 if
// the mode changed. Needs an evaluation at the current state.
int spr__contact_cross(const sprModel* m, sprData* d, int c) {
  const sprContactParams* p = &m->con_params[c];
  if (m->priv->cgeom || p->friction != SPR_FRICTION_STICK_SLIP || d->con_depth[c] <= 0) return 0;
  const double* n = m->ground.normal;
  double centre[3], pc[3], arm[3], v[3], vt[3];
  spr__contact_point(m, d, c, centre, pc, arm, v);
  double* anchor = d->priv->con_anchor + 3 * c;
  if (d->con_mode[c] == SPR_CONTACT_STICK) {
    // break away: the stored stiction energy is lost
    d->priv->quad[QUAD_D_GROUND] += stiction_energy(p, pc, anchor, n);
    d->con_mode[c] = SPR_CONTACT_SLIP;
    return 1;
  }
  if (d->con_mode[c] == SPR_CONTACT_SLIP) {
    tangential(vt, v, n);
    v3_copy(anchor, pc);
    v3_copy(d->priv->con_vt + 3 * c, vt);
    d->con_mode[c] = SPR_CONTACT_STICK;
    return 1;
  }
  return 0;
}

// fastest vibration of one contact's laws on a body of the given mass, rad/s
double spr__contact_law_frequency(const sprContactParams* p, double mass) {
  // linearised normal stiffness at a millimetre of penetration for Hunt-Crossley n > 1
  double k = p->normal == SPR_NORMAL_HUNT_CROSSLEY && p->n > 1 ? p->k * p->n * pow(1e-3, p->n - 1) : p->k;
  double w = sqrt(k / mass);
  if (p->normal == SPR_NORMAL_KELVIN_VOIGT && 0.5 * p->c / mass > w) w = 0.5 * p->c / mass;
  if (p->friction == SPR_FRICTION_STICK_SLIP) {
    double wt = sqrt(p->k_t / mass);
    if (0.5 * p->d_t / mass > wt) wt = 0.5 * p->d_t / mass;
    if (wt > w) w = wt;
  }
  return w;
}

double spr__contact_max_frequency(const sprModel* m, const char** which) {
  double wmax = 0;
  for (int c = 0; c < m->ncontact; c++) {
    if (!(m->body_mass[m->con_body[c]] > 0))
      continue; // a massless frame moves with the bodies below it: no own vibration
    double w = spr__contact_law_frequency(&m->con_params[c], m->body_mass[m->con_body[c]]);
    if (w > wmax) {
      wmax = w;
      if (which) *which = m->con_name[c];
    }
  }
  if (m->priv->cgeom) spr__geom_max_frequency(m, &wmax, which);
  return wmax;
}
