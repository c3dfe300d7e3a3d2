/* sprung — engine/spec.c: the mutable builder. Every add_* validates its definition at once,
 * so a caller (or the URDF loader) learns which element is wrong; structure (tree, root) is
 * checked by spr_compile. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "contact_priv.h"
#include "mathx.h"

sprOptions spr_options_default(void) {
  sprOptions o;
  memset(&o, 0, sizeof o);
  o.timestep = 0.0;
  o.integrator = SPR_INTEGRATOR_EULER;
  o.gravity[2] = -9.81;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  o.backend = SPR_BACKEND_BULLET;
  return o;
}

static const char* const kBackendNames[] = {"bullet", "native"};

sprStatus spr_backend_from_name(const char* name, sprBackendType* out) {
  if (!name || !out) return SPR_ERR_INVALID;
  for (int i = 0; i < (int)(sizeof kBackendNames / sizeof kBackendNames[0]); i++)
    if (strcmp(name, kBackendNames[i]) == 0) {
      *out = (sprBackendType)i;
      return SPR_OK;
    }
  return SPR_ERR_INVALID;
}

const char* spr_backend_name(sprBackendType b) {
  return (int)b >= 0 && (int)b < (int)(sizeof kBackendNames / sizeof kBackendNames[0]) ? kBackendNames[b] : "?";
}

sprBodyDef spr_body_def_default(void) {
  sprBodyDef b;
  memset(&b, 0, sizeof b);
  b.mass = 1.0;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 1e-3;
  return b;
}

sprJointDef spr_joint_def_default(void) {
  sprJointDef j;
  memset(&j, 0, sizeof j);
  j.type = SPR_JOINT_REVOLUTE;
  j.parent = SPR_NONE;
  j.child = SPR_NONE;
  j.axis[1] = 1.0;
  j.limit_stiffness = 0.0; // automatic, see spr_compile
  j.limit_damping = 0.0;
  return j;
}

sprRootDef spr_root_def_default(void) {
  sprRootDef r;
  memset(&r, 0, sizeof r);
  r.name = "root";
  r.type = SPR_ROOT_FIXED;
  r.axis[2] = 1.0;
  r.q0[3] = 1.0; // floating: identity quaternion (w at index 3)
  return r;
}

sprSpec* spr_spec_new(void) {
  sprSpec* s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->opt = spr_options_default();
  s->root = spr_root_def_default();
  s->root.name = spr__strdup("root");
  s->ground = spr_ground_def_default();
  if (!s->root.name) {
    free(s);
    return NULL;
  }
  return s;
}

void spr_spec_free(sprSpec* s) {
  if (!s) return;
  for (int i = 0; i < s->nbody; i++) free((char*)s->body[i].name);
  for (int i = 0; i < s->njoint; i++) free((char*)s->joint[i].name);
  for (int i = 0; i < s->ncontact; i++) free((char*)s->contact[i].name);
  for (int i = 0; i < s->nact; i++) {
    free(s->act[i].name);
    free(s->act[i].param);
    free(s->act[i].table);
  }
  free(s->body);
  free(s->joint);
  free(s->body_index);
  free(s->joint_index);
  free(s->body_parent_joint);
  free(s->presc_fn);
  free(s->presc_user);
  free(s->contact);
  spr__geom_spec_free(s->cgeom);
  free(s->act);
  spr__spec_geom_free(s->geom);
  for (int i = 0; i < s->nfile; i++) free(s->file[i]);
  free(s->file);
  free((char*)s->root.name);
  free(s->name);
  free(s);
}

int spr_spec_file_count(const sprSpec* s) { return s ? s->nfile : 0; }

const char* spr_spec_file(const sprSpec* s, int i) { return s && i >= 0 && i < s->nfile ? s->file[i] : NULL; }

sprStatus spr_spec_add_file(sprSpec* s, const char* path) {
  if (!s || !path || !path[0]) return SPR_ERR_INVALID;
  // a linear scan: models name tens to hundreds of files, and this runs once per file at load
  for (int i = 0; i < s->nfile; i++)
    if (strcmp(s->file[i], path) == 0) return SPR_OK;
  if (s->nfile == s->cap_file) {
    int cap = s->cap_file ? 2 * s->cap_file : 8;
    char** f = realloc(s->file, (size_t)cap * sizeof *f);
    if (!f) return SPR_ERR_NOMEM;
    s->file = f;
    s->cap_file = cap;
  }
  if (!(s->file[s->nfile] = spr__strdup(path))) return SPR_ERR_NOMEM;
  s->nfile++;
  return SPR_OK;
}

const char* spr_spec_error(const sprSpec* s) { return s ? s->error : "no spec"; }

const sprRootInfo spr__root_info[SPR__NROOT] = {
    [SPR_ROOT_FIXED] = {"fixed", 0, 0, 0, {0}, {0}},
    [SPR_ROOT_SLIDER] = {"slider", 1, 1, 1, {""}, {""}},
    [SPR_ROOT_PLANAR_XZ] = {"planar_xz", 2, 2, 2, {"_x", "_z"}, {"_x", "_z"}},
    [SPR_ROOT_PLANAR_XZ_PITCH] = {"planar_xz_pitch", 3, 3, 2, {"_x", "_z", "_pitch"}, {"_x", "_z", "_pitch"}},
    [SPR_ROOT_FLOATING] = {"floating",
                           7,
                           6,
                           3,
                           {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"},
                           {"_vx", "_vy", "_vz", "_wx", "_wy", "_wz"}},
};

// index of a root coordinate name, or -1
static int root_coord(const sprSpec* s, const char* coord, int velocity) {
  size_t n = strlen(s->root.name);
  if (strncmp(coord, s->root.name, n) != 0) return -1;
  const sprRootInfo* r = &spr__root_info[s->root.type];
  for (int k = 0; k < (velocity ? r->nv : r->nq); k++)
    if (strcmp(coord + n, velocity ? r->vsuffix[k] : r->qsuffix[k]) == 0) return k;
  return -1;
}

sprStatus spr_spec_set_initial(sprSpec* s, const char* coord, int velocity, double value) {
  if (!s || !coord)
    return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_initial: %s is NULL", !s ? "spec" : "coordinate name");
  if (!isfinite(value)) {
    snprintf(s->error, sizeof s->error, "initial %s of '%s' must be finite", velocity ? "velocity" : "position", coord);
    return SPR_ERR_INVALID;
  }
  int j = spr_spec_find_joint(s, coord);
  if (j != SPR_NONE && s->joint[j].type != SPR_JOINT_FIXED) {
    if (velocity)
      s->joint[j].qd0 = value;
    else
      s->joint[j].q0 = value;
    return SPR_OK;
  }
  int k = root_coord(s, coord, velocity);
  if (k < 0) {
    snprintf(s->error, sizeof s->error, "the model has no %s named '%s'", velocity ? "velocity" : "coordinate", coord);
    return SPR_ERR_INVALID;
  }
  if (velocity)
    s->root.qd0[k] = value;
  else
    s->root.q0[k] = value;
  return SPR_OK;
}

int spr_spec_coord_is_linear(const sprSpec* s, const char* coord, int velocity) {
  if (!s || !coord) return -1;
  int j = spr_spec_find_joint(s, coord);
  if (j != SPR_NONE) return s->joint[j].type == SPR_JOINT_PRISMATIC;
  int k = root_coord(s, coord, velocity);
  if (k < 0) return -1;
  return k < spr__root_info[s->root.type].nlinear;
}

#define SPEC_FAIL(s, ...) \
  do { \
    snprintf((s)->error, sizeof(s)->error, __VA_ARGS__); \
    return SPR_NONE; \
  } while (0)

static int grow(void** arr, int* cap, int n, size_t elem) {
  if (n < *cap) return 0;
  int nc = *cap ? 2 * *cap : 8;
  void* p = realloc(*arr, (size_t)nc * elem);
  if (!p) return -1;
  *arr = p;
  *cap = nc;
  return 0;
}

static int finite_n(const double* v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

sprStatus spr_spec_set_name(sprSpec* s, const char* name) {
  if (!s || !name) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_name: %s is NULL", !s ? "spec" : "name");
  char* c = spr__strdup(name);
  if (!c) return SPR__FAIL(s, SPR_ERR_NOMEM, "spr_spec_set_name: out of memory");
  free(s->name);
  s->name = c;
  return SPR_OK;
}

int spr__body_massless(const sprBodyDef* def) {
  if (def->mass != 0) return 0;
  for (int k = 0; k < 6; k++)
    if (def->inertia[k] != 0) return 0;
  return 1;
}

int spr__check_body(const sprBodyDef* def, char* err, size_t errsz) {
  if (spr__body_massless(def)) {
    if (!finite_n(def->com, 3)) {
      spr__err(err, errsz, "centre of mass must be finite");
      return -1;
    }
    return 0; // a massless frame: spr_compile checks that something below it carries mass
  }
  if (!isfinite(def->mass) || def->mass <= 0) {
    spr__err(err, errsz, "mass must be positive and finite (got %g kg; 0 with a zero inertia is a massless frame)",
             def->mass);
    return -1;
  }
  if (!finite_n(def->com, 3) || !finite_n(def->inertia, 6)) {
    spr__err(err, errsz, "centre of mass and inertia must be finite");
    return -1;
  }
  const double* I = def->inertia;
  double A[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
  double l[3], V[9];
  m3_sym_eig(A, l, V);
  double lmax = fmax(fabs(l[0]), fmax(fabs(l[1]), fabs(l[2])));
  for (int k = 0; k < 3; k++) {
    if (!(l[k] > 1e-12 * lmax) || l[k] <= 0) {
      spr__err(err, errsz,
               "inertia is not positive definite (principal moments %g, %g, %g kg m^2; "
               "a point mass needs a small positive inertia)",
               l[0], l[1], l[2]);
      return -1;
    }
  }
  // principal moments of a rigid body satisfy the triangle inequality I1 + I2 >= I3
  for (int k = 0; k < 3; k++) {
    double a = l[(k + 1) % 3], b = l[(k + 2) % 3];
    if (a + b < l[k] * (1 - 1e-9)) {
      spr__err(err, errsz,
               "inertia violates the triangle inequality (principal moments %g, %g, %g kg m^2: "
               "%g + %g < %g)",
               l[0], l[1], l[2], a, b, l[k]);
      return -1;
    }
  }
  return 0;
}

// ---------------------------------------------------------------- name indexes

static unsigned name_hash(const char* k) {
  unsigned h = 2166136261u;
  for (; *k; k++) h = (h ^ (unsigned char)*k) * 16777619u;
  return h;
}

static const char* body_name_at(const sprSpec* s, int i) { return s->body[i].name; }
static const char* joint_name_at(const sprSpec* s, int i) { return s->joint[i].name; }

static int index_find(const sprSpec* s, const int* tab, int cap, const char* (*name_at)(const sprSpec*, int),
                      const char* name) {
  if (!tab) return SPR_NONE;
  for (unsigned i = name_hash(name) & (unsigned)(cap - 1);; i = (i + 1) & (unsigned)(cap - 1)) {
    if (!tab[i]) return SPR_NONE;
    if (strcmp(name_at(s, tab[i] - 1), name) == 0) return tab[i] - 1;
  }
}

// add id (whose name is already stored) to the index, growing it to keep it at most half full;
// all n entries are re-inserted on growth. 0, or -1 if out of memory.
static int index_add(const sprSpec* s, int** tab, int* cap, int n, const char* (*name_at)(const sprSpec*, int),
                     int id) {
  if (2 * (n + 1) > *cap) {
    int nc = *cap ? 2 * *cap : 16;
    while (2 * (n + 1) > nc) nc *= 2;
    int* t = calloc((size_t)nc, sizeof(int));
    if (!t) return -1;
    free(*tab);
    *tab = t;
    *cap = nc;
    for (int k = 0; k < n; k++)
      if (k != id) index_add(s, tab, cap, k, name_at, k);
  }
  unsigned i = name_hash(name_at(s, id)) & (unsigned)(*cap - 1);
  while ((*tab)[i]) i = (i + 1) & (unsigned)(*cap - 1);
  (*tab)[i] = id + 1;
  return 0;
}

int spr_spec_find_body(const sprSpec* s, const char* name) {
  if (!s || !name) return SPR_NONE;
  return index_find(s, s->body_index, s->body_index_cap, body_name_at, name);
}

int spr_spec_find_joint(const sprSpec* s, const char* name) {
  if (!s || !name) return SPR_NONE;
  return index_find(s, s->joint_index, s->joint_index_cap, joint_name_at, name);
}

int spr_spec_body_count(const sprSpec* s) { return s ? s->nbody : 0; }
int spr_spec_joint_count(const sprSpec* s) { return s ? s->njoint : 0; }

sprJointDef* spr_spec_joint(sprSpec* s, int joint) {
  if (!s || joint < 0 || joint >= s->njoint) return NULL;
  return &s->joint[joint];
}

sprRootDef* spr_spec_root(sprSpec* s) { return s ? &s->root : NULL; }

int spr_spec_add_body(sprSpec* s, const sprBodyDef* def) {
  if (!s) return SPR_NONE;
  if (!def) SPEC_FAIL(s, "body definition is NULL");
  if (!def->name || !def->name[0]) SPEC_FAIL(s, "body %d: name is empty", s->nbody);
  if (spr_spec_find_body(s, def->name) != SPR_NONE) SPEC_FAIL(s, "body '%s': name used twice", def->name);
  char msg[256];
  if (spr__check_body(def, msg, sizeof msg)) SPEC_FAIL(s, "body '%s': %s", def->name, msg);
  int bcap = s->cap_body;
  if (grow((void**)&s->body, &s->cap_body, s->nbody, sizeof *s->body)) SPEC_FAIL(s, "out of memory");
  sprBodyDef b = *def;
  b.name = spr__strdup(def->name);
  if (!b.name) SPEC_FAIL(s, "out of memory");
  s->body[s->nbody] = b;
  int* bp =
      bcap == s->cap_body ? s->body_parent_joint : realloc(s->body_parent_joint, (size_t)s->cap_body * sizeof(int));
  if (!bp || index_add(s, &s->body_index, &s->body_index_cap, s->nbody, body_name_at, s->nbody)) {
    if (bp) s->body_parent_joint = bp;
    free((char*)b.name);
    SPEC_FAIL(s, "out of memory");
  }
  s->body_parent_joint = bp;
  bp[s->nbody] = -1;
  return s->nbody++;
}

int spr_spec_add_joint(sprSpec* s, const sprJointDef* def) {
  if (!s) return SPR_NONE;
  if (!def) SPEC_FAIL(s, "joint definition is NULL");
  const char* nm = def->name;
  if (!nm || !nm[0]) SPEC_FAIL(s, "joint %d: name is empty", s->njoint);
  if (spr_spec_find_joint(s, nm) != SPR_NONE || strcmp(nm, s->root.name) == 0)
    SPEC_FAIL(s, "joint '%s': name used twice", nm);
  char msg[256];
  if (spr__check_joint(def, s->nbody, msg, sizeof msg)) SPEC_FAIL(s, "%s", msg);
  // the index may be stale after edits through spr_spec_joint(): then spr_compile finds it
  int pj = s->body_parent_joint[def->child];
  if (pj >= 0 && pj < s->njoint && s->joint[pj].child == def->child)
    SPEC_FAIL(s, "joint '%s': body '%s' already has parent joint '%s'", nm, s->body[def->child].name,
              s->joint[pj].name);
  int cap = s->cap_joint;
  if (grow((void**)&s->joint, &s->cap_joint, s->njoint, sizeof *s->joint)) SPEC_FAIL(s, "out of memory");
  if (s->cap_joint != cap) {
    sprMotionFn* f = realloc(s->presc_fn, (size_t)s->cap_joint * sizeof *f);
    if (f) s->presc_fn = f;
    void** u = realloc(s->presc_user, (size_t)s->cap_joint * sizeof *u);
    if (u) s->presc_user = u;
    if (!f || !u) SPEC_FAIL(s, "out of memory");
  }
  s->presc_fn[s->njoint] = NULL;
  s->presc_user[s->njoint] = NULL;
  sprJointDef j = *def;
  j.name = spr__strdup(nm);
  if (!j.name) SPEC_FAIL(s, "out of memory");
  s->joint[s->njoint] = j;
  if (index_add(s, &s->joint_index, &s->joint_index_cap, s->njoint, joint_name_at, s->njoint)) {
    free((char*)j.name);
    SPEC_FAIL(s, "out of memory");
  }
  s->body_parent_joint[def->child] = s->njoint;
  return s->njoint++;
}

sprStatus spr_spec_set_prescribed(sprSpec* s, int joint, sprMotionFn fn, void* user) {
  if (!s) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_prescribed: spec is NULL");
  if (joint < 0 || joint >= s->njoint || s->joint[joint].type == SPR_JOINT_FIXED) {
    snprintf(s->error, sizeof s->error, "prescribed motion: joint %d does not exist or is fixed", joint);
    return SPR_ERR_INVALID;
  }
  s->presc_fn[joint] = fn;
  s->presc_user[joint] = user;
  return SPR_OK;
}

sprStatus spr_spec_set_root(sprSpec* s, const sprRootDef* def) {
  if (!s || !def) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_root: %s is NULL", !s ? "spec" : "definition");
  const char* nm = def->name && def->name[0] ? def->name : "root";
  if (spr_spec_find_joint(s, nm) != SPR_NONE) {
    snprintf(s->error, sizeof s->error, "root joint '%s': name used by another joint", nm);
    return SPR_ERR_INVALID;
  }
  sprRootDef r = *def;
  r.name = nm;
  if (spr__check_root(&r, s->error, sizeof s->error)) return SPR_ERR_INVALID;
  char* c = spr__strdup(nm);
  if (!c) return SPR__FAIL(s, SPR_ERR_NOMEM, "root joint '%s': out of memory", nm);
  free((char*)s->root.name);
  s->root = *def;
  s->root.name = c;
  return SPR_OK;
}

sprStatus spr_spec_set_options(sprSpec* s, const sprOptions* opt) {
  if (!s || !opt) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_options: %s is NULL", !s ? "spec" : "options");
  if (!isfinite(opt->timestep) || opt->timestep < 0) {
    snprintf(s->error, sizeof s->error, "time step must be positive and finite (got %g s; 0 = automatic)",
             opt->timestep);
    return SPR_ERR_INVALID;
  }
  if (!strcmp(spr_backend_name(opt->backend), "?")) {
    snprintf(s->error, sizeof s->error, "unknown backend %d (" SPR_BACKENDS_LIST ")", (int)opt->backend);
    return SPR_ERR_INVALID;
  }
  if (!strcmp(spr_integrator_name(opt->integrator), "?")) {
    snprintf(s->error, sizeof s->error, "unknown integrator %d (" SPR_INTEGRATORS_LIST ")", (int)opt->integrator);
    return SPR_ERR_INVALID;
  }
  if (!(opt->rtol > 0) || !isfinite(opt->rtol) || !(opt->atol > 0) || !isfinite(opt->atol)) {
    snprintf(s->error, sizeof s->error,
             "integrator tolerances must be positive and finite (got rtol = %g, atol = %g; defaults 1e-6, 1e-8)",
             opt->rtol, opt->atol);
    return SPR_ERR_INVALID;
  }
  if (!finite_n(opt->gravity, 3)) {
    snprintf(s->error, sizeof s->error, "gravity must be finite");
    return SPR_ERR_INVALID;
  }
  s->opt = *opt;
  return SPR_OK;
}

sprOptions spr_spec_options(const sprSpec* s) { return s ? s->opt : spr_options_default(); }

// ---------------------------------------------------------------- contacts

int spr_spec_add_contact(sprSpec* s, const sprContactDef* def) {
  if (!s) return SPR_NONE;
  if (!def) SPEC_FAIL(s, "contact definition is NULL");
  if (def->body < 0 || def->body >= s->nbody)
    SPEC_FAIL(s, "contact %s: body %d does not exist", def->name ? def->name : "", def->body);
  char nm[128];
  if (def->name && def->name[0])
    snprintf(nm, sizeof nm, "%s", def->name);
  else
    snprintf(nm, sizeof nm, "%s:c%d", s->body[def->body].name, s->ncontact);
  for (int i = 0; i < s->ncontact; i++)
    if (strcmp(s->contact[i].name, nm) == 0) SPEC_FAIL(s, "contact '%s': name used twice", nm);
  if (!finite_n(def->pos, 3) || !isfinite(def->radius) || def->radius < 0)
    SPEC_FAIL(s, "contact '%s': position must be finite and radius >= 0 (got %g m)", nm, def->radius);
  char msg[256];
  if (spr_contact_params_check(&def->params, msg, sizeof msg) != SPR_OK) SPEC_FAIL(s, "contact '%s': %s", nm, msg);
  if (grow((void**)&s->contact, &s->cap_contact, s->ncontact, sizeof *s->contact)) SPEC_FAIL(s, "out of memory");
  sprContactDef c = *def;
  c.name = spr__strdup(nm);
  if (!c.name) SPEC_FAIL(s, "out of memory");
  s->contact[s->ncontact] = c;
  return s->ncontact++;
}

int spr_spec_contact_count(const sprSpec* s) { return s ? s->ncontact : 0; }

sprContactDef* spr_spec_contact(sprSpec* s, int contact) {
  if (!s || contact < 0 || contact >= s->ncontact) return NULL;
  return &s->contact[contact];
}

sprStatus spr_spec_set_ground(sprSpec* s, const sprGroundDef* def) {
  if (!s || !def) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_ground: %s is NULL", !s ? "spec" : "definition");
  double n = v3_norm(def->normal);
  if (!finite_n(def->normal, 3) || !isfinite(def->height) || n < 1e-12) {
    snprintf(s->error, sizeof s->error, "ground: normal must be finite and non-zero, height finite");
    return SPR_ERR_INVALID;
  }
  s->ground = *def;
  v3_scale(s->ground.normal, def->normal, 1.0 / n);
  return SPR_OK;
}

// ---------------------------------------------------------------- actuators

int spr_spec_add_actuator(sprSpec* s, const char* plugin, const char* name, const int* joints, int njoint) {
  if (!s) return SPR_NONE;
  const sprActuatorPlugin* p = plugin ? spr_plugin_find(plugin) : NULL;
  if (!p)
    SPEC_FAIL(s, "actuator %s: unknown plugin '%s' (see `sprung plugins`)", name ? name : "",
              plugin ? plugin : "(null)");
  if (njoint != p->njoint)
    SPEC_FAIL(s, "actuator %s: plugin '%s' acts on %d joint(s), %d given", name ? name : "", p->name, p->njoint,
              njoint);
  for (int k = 0; k < njoint; k++) {
    if (!joints || joints[k] < 0 || joints[k] >= s->njoint)
      SPEC_FAIL(s, "actuator %s: joint %d does not exist", name ? name : p->name, joints ? joints[k] : -1);
    if (s->joint[joints[k]].type == SPR_JOINT_FIXED)
      SPEC_FAIL(s, "actuator %s: joint '%s' is fixed", name ? name : p->name, s->joint[joints[k]].name);
  }
  if (njoint == 2 && joints[0] == joints[1])
    SPEC_FAIL(s, "actuator %s: the two joints must differ", name ? name : p->name);
  char nm[128];
  if (name && name[0])
    snprintf(nm, sizeof nm, "%s", name);
  else
    snprintf(nm, sizeof nm, "%s:%s", p->name, s->joint[joints[0]].name);
  if (spr_spec_find_actuator(s, nm) != SPR_NONE) SPEC_FAIL(s, "actuator '%s': name used twice", nm);
  if (grow((void**)&s->act, &s->cap_act, s->nact, sizeof *s->act)) SPEC_FAIL(s, "out of memory");
  sprSpecActuator a;
  memset(&a, 0, sizeof a);
  a.name = spr__strdup(nm);
  a.plugin = p;
  a.njoint = njoint;
  a.joint[0] = a.joint[1] = SPR_NONE;
  for (int k = 0; k < njoint; k++) a.joint[k] = joints[k];
  a.param = calloc((size_t)(p->nparam ? p->nparam : 1), sizeof(double));
  if (!a.name || !a.param) {
    free(a.name);
    free(a.param);
    SPEC_FAIL(s, "out of memory");
  }
  for (int k = 0; k < p->nparam; k++) a.param[k] = p->params[k].dflt;
  s->act[s->nact] = a;
  return s->nact++;
}

sprStatus spr_spec_set_actuator_param(sprSpec* s, int act, const char* param, double value) {
  if (!s) return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_actuator_param: spec is NULL");
  if (act < 0 || act >= s->nact) {
    snprintf(s->error, sizeof s->error, "actuator %d does not exist", act);
    return SPR_ERR_INVALID;
  }
  sprSpecActuator* a = &s->act[act];
  int k = spr_plugin_param_index(a->plugin, param);
  if (k < 0) {
    char list[256] = "";
    for (int i = 0; i < a->plugin->nparam; i++) {
      strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
      strncat(list, a->plugin->params[i].name, sizeof list - strlen(list) - 1);
    }
    snprintf(s->error, sizeof s->error, "actuator '%s': plugin '%s' has no parameter '%s' (it has: %s)", a->name,
             a->plugin->name, param ? param : "(null)", list);
    return SPR_ERR_INVALID;
  }
  const sprParam* pp = &a->plugin->params[k];
  // NaN never; an infinity only where the declared range includes it (e.g. tau_max = inf: no limit)
  if (isnan(value) || value < pp->min || value > pp->max) {
    snprintf(s->error, sizeof s->error, "actuator '%s': parameter '%s' = %g %s is outside [%g, %g]", a->name, pp->name,
             value, pp->unit, pp->min, pp->max);
    return SPR_ERR_INVALID;
  }
  a->param[k] = value;
  return SPR_OK;
}

double spr_spec_actuator_param(const sprSpec* s, int act, const char* param) {
  if (!s || act < 0 || act >= s->nact) return NAN;
  int k = spr_plugin_param_index(s->act[act].plugin, param);
  return k < 0 ? NAN : s->act[act].param[k];
}

sprStatus spr_spec_set_actuator_table(sprSpec* s, int act, const double* values, int n) {
  if (!s || act < 0 || act >= s->nact || n < 0 || (n > 0 && !values))
    return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_actuator_table: %s",
                     !s                          ? "spec is NULL"
                     : act < 0 || act >= s->nact ? "actuator id out of range"
                                                 : "bad table (n < 0 or values NULL)");
  if (!finite_n(values, n)) {
    snprintf(s->error, sizeof s->error, "actuator '%s': table has a non-finite value", s->act[act].name);
    return SPR_ERR_INVALID;
  }
  double* t = NULL;
  if (n > 0) {
    t = malloc((size_t)n * sizeof(double));
    if (!t) return SPR__FAIL(s, SPR_ERR_NOMEM, "actuator '%s': out of memory for a table of %d", s->act[act].name, n);
    memcpy(t, values, (size_t)n * sizeof(double));
  }
  free(s->act[act].table);
  s->act[act].table = t;
  s->act[act].ntable = n;
  return SPR_OK;
}

sprStatus spr_spec_set_actuator_reference(sprSpec* s, int act, sprReferenceFn fn, void* user) {
  if (!s || act < 0 || act >= s->nact)
    return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_set_actuator_reference: %s",
                     !s ? "spec is NULL" : "actuator id out of range");
  s->act[act].ref = fn;
  s->act[act].ref_user = user;
  return SPR_OK;
}

sprStatus spr_spec_remove_actuator(sprSpec* s, int act) {
  if (!s || act < 0 || act >= s->nact)
    return SPR__FAIL(s, SPR_ERR_INVALID, "spr_spec_remove_actuator: %s",
                     !s ? "spec is NULL" : "actuator id out of range");
  free(s->act[act].name);
  free(s->act[act].param);
  free(s->act[act].table);
  memmove(&s->act[act], &s->act[act + 1], (size_t)(s->nact - act - 1) * sizeof *s->act);
  s->nact--;
  return SPR_OK;
}

int spr_spec_actuator_joints(const sprSpec* s, int act, int* joints) {
  if (!s || act < 0 || act >= s->nact) return 0;
  for (int k = 0; k < s->act[act].njoint; k++)
    if (joints) joints[k] = s->act[act].joint[k];
  return s->act[act].njoint;
}

int spr_spec_find_actuator(const sprSpec* s, const char* name) {
  if (!s || !name) return SPR_NONE;
  for (int i = 0; i < s->nact; i++)
    if (strcmp(s->act[i].name, name) == 0) return i;
  return SPR_NONE;
}

int spr_spec_actuator_count(const sprSpec* s) { return s ? s->nact : 0; }

const sprActuatorPlugin* spr_spec_actuator_plugin(const sprSpec* s, int act) {
  return s && act >= 0 && act < s->nact ? s->act[act].plugin : NULL;
}
