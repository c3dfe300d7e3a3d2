/* sprung — engine/actuators.c: the plugin registry, the shared-object loader, and running
 * actuator instances inside an evaluation. The plugins themselves live in actuators/. */
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "plugin_v1.h"

// built-in plugin tables (actuators/builtin.c)
const sprActuatorPlugin* const* spr__builtin_plugins(int* n);

// A registered plugin: the registry's own copy of the table (first member, so an entry is
// found from the table pointer the model keeps), the address it was registered from, and for
// an ABI 1 plugin its original table, whose callbacks the copy's adapters call.
typedef struct Entry {
  sprActuatorPlugin table;
  const void* origin;
  const sprActuatorPluginV1* v1;
} Entry;

enum { MAX_PLUGINS = 256 };
static Entry g_plugins[MAX_PLUGINS];
static int g_nplugins = 0;
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

// the smallest ABI 2 table: the one that ended with post (later versions only append)
#define MIN_TABLE_SIZE (offsetof(sprActuatorPlugin, post) + sizeof(((sprActuatorPlugin*)0)->post))

static int valid_name(const char* s) {
  if (!s || !s[0]) return 0;
  for (const char* c = s; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_' || *c == '-'))
      return 0;
  return 1;
}

// ---------------------------------------------------------------- ABI 1 adapters

static const sprActuatorPluginV1* v1_of(const sprActuatorContext* c) { return ((const Entry*)c->plugin)->v1; }

static sprActuatorIOv1 v1_io(const sprActuatorContext* c) {
  sprActuatorIOv1 io;
  memset(&io, 0, sizeof io);
  io.t = c->t;
  io.njoint = c->njoint;
  io.joint = c->joint;
  io.q = c->q;
  io.qd = c->qd;
  io.p = c->p;
  io.table = c->table;
  io.ntable = c->ntable;
  io.ref = c->ref;
  io.ref_user = c->ref_user;
  return io;
}

static void v1_init(const sprActuatorInit* a) {
  sprActuatorIOv1 io = v1_io(&a->ctx);
  io.x = a->x; // ABI 1 passed the zeroed coordinates being initialised
  io.xd = a->xd;
  io.s = a->s;
  io.x_init = a->x;
  io.xd_init = a->xd;
  io.s_init = a->s;
  v1_of(&a->ctx)->init(&io);
}

static void v1_compute(const sprActuatorCompute* a) {
  sprActuatorIOv1 io = v1_io(&a->ctx);
  io.x = a->x;
  io.xd = a->xd;
  io.s = a->s;
  io.xdd = a->xdd;
  io.sd = a->sd;
  io.out = a->out;
  v1_of(&a->ctx)->compute(&io);
}

static void v1_post(const sprActuatorPost* a) {
  sprActuatorIOv1 io = v1_io(&a->ctx);
  io.x = a->x;
  io.xd = a->xd;
  io.s = a->s;
  io.qdd = a->qdd;
  io.out = a->out;
  v1_of(&a->ctx)->post(&io);
}

// ---------------------------------------------------------------- registration

// Copy the table at p into e (zeroed first): struct_size bytes of an ABI 2 table, or the
// fields of an ABI 1 table with adapters for its callbacks.
static sprStatus copy_table(const sprActuatorPlugin* p, Entry* e, char* err, size_t errsz) {
  memset(e, 0, sizeof *e);
  if (!p) {
    spr__err(err, errsz, "plugin table is NULL");
    return SPR_ERR_PLUGIN;
  }
  if (p->abi == 1) {
    const sprActuatorPluginV1* o = (const sprActuatorPluginV1*)(const void*)p;
    sprActuatorPlugin* t = &e->table;
    t->abi = SPR_PLUGIN_ABI;
    t->struct_size = (unsigned)sizeof *t;
    t->name = o->name;
    t->summary = o->summary;
    t->njoint = o->njoint;
    t->ncoord = o->ncoord;
    t->nstate = o->nstate;
    t->nparam = o->nparam;
    t->params = o->params;
    t->nextra = o->nextra;
    t->extra_names = o->extra_names;
    t->validate = o->validate;
    t->armature = o->armature;
    t->init = o->init ? v1_init : NULL;
    t->compute = o->compute ? v1_compute : NULL;
    t->post = o->post ? v1_post : NULL;
    e->v1 = o;
    e->origin = p;
    return SPR_OK;
  }
  if (p->abi != SPR_PLUGIN_ABI) {
    spr__err(err, errsz,
             "plugin table has plugin ABI version %d; this sprung loads versions 1 and %d (rebuild the "
             "plugin against this sprung's plugin.h)",
             p->abi, SPR_PLUGIN_ABI);
    return SPR_ERR_PLUGIN;
  }
  if (p->struct_size < MIN_TABLE_SIZE) {
    spr__err(err, errsz,
             "plugin table is %u bytes, smaller than any ABI %d table (%zu): set it with "
             "spr_plugin_default() or SPR_PLUGIN_TABLE_HEADER",
             p->struct_size, SPR_PLUGIN_ABI, (size_t)MIN_TABLE_SIZE);
    return SPR_ERR_PLUGIN;
  }
  if (p->struct_size > sizeof(sprActuatorPlugin)) {
    spr__err(err, errsz,
             "plugin '%s' has a %u-byte table, larger than this sprung's (%zu): it was built against a "
             "newer plugin.h; rebuild it against this sprung's",
             valid_name(p->name) ? p->name : "?", p->struct_size, sizeof(sprActuatorPlugin));
    return SPR_ERR_PLUGIN;
  }
  // fields the plugin's header did not have stay zero: unknown callbacks read as NULL
  memcpy(&e->table, p, p->struct_size);
  e->table.struct_size = (unsigned)sizeof e->table;
  e->origin = p;
  return SPR_OK;
}

static sprStatus check_table(const sprActuatorPlugin* p, char* err, size_t errsz) {
  if (!valid_name(p->name)) {
    spr__err(err, errsz, "plugin name '%s' is empty or has characters other than letters, digits, '_' and '-'",
             p->name ? p->name : "(null)");
    return SPR_ERR_PLUGIN;
  }
  if (p->njoint < 1 || p->njoint > SPR_ACT_MAXJOINT) {
    spr__err(err, errsz, "plugin '%s': njoint must be 1 or 2 (got %d)", p->name, p->njoint);
    return SPR_ERR_PLUGIN;
  }
  if (p->ncoord < 0 || p->nstate < 0 || p->nparam < 0 || (p->nparam > 0 && !p->params) || p->nextra < 0 ||
      p->nextra > SPR_ACT_NEXTRA || (p->nextra > 0 && !p->extra_names)) {
    spr__err(err, errsz, "plugin '%s': bad sizes (ncoord %d, nstate %d, nparam %d, nextra %d)", p->name, p->ncoord,
             p->nstate, p->nparam, p->nextra);
    return SPR_ERR_PLUGIN;
  }
  if (p->instance_size > ((size_t)1 << 24)) {
    spr__err(err, errsz, "plugin '%s': instance_size %zu bytes is more than 16 MiB per instance", p->name,
             p->instance_size);
    return SPR_ERR_PLUGIN;
  }
  if (!p->compute || ((p->ncoord + p->nstate) > 0 && !p->init)) {
    spr__err(err, errsz, "plugin '%s': compute (and init, when it has internal state) are required", p->name);
    return SPR_ERR_PLUGIN;
  }
  for (int k = 0; k < p->nparam; k++) {
    const sprParam* q = &p->params[k];
    if (!valid_name(q->name) || !q->unit || !q->doc || !(q->min <= q->max) ||
        (!isnan(q->dflt) && (q->dflt < q->min || q->dflt > q->max))) {
      spr__err(err, errsz, "plugin '%s': parameter %d ('%s') is malformed (name, unit, doc, range, default)", p->name,
               k, q->name ? q->name : "(null)");
      return SPR_ERR_PLUGIN;
    }
    for (int j = 0; j < k; j++)
      if (strcmp(p->params[j].name, q->name) == 0) {
        spr__err(err, errsz, "plugin '%s': parameter '%s' declared twice", p->name, q->name);
        return SPR_ERR_PLUGIN;
      }
  }
  return SPR_OK;
}

static sprStatus register_locked(const sprActuatorPlugin* p, const sprActuatorPlugin** out, char* err, size_t errsz) {
  for (int i = 0; i < g_nplugins; i++)
    if (p && g_plugins[i].origin == (const void*)p) {
      if (out) *out = &g_plugins[i].table;
      return SPR_OK;
    }
  Entry e;
  sprStatus st = copy_table(p, &e, err, errsz);
  if (st == SPR_OK) st = check_table(&e.table, err, errsz);
  if (st != SPR_OK) return st;
  for (int i = 0; i < g_nplugins; i++)
    if (strcmp(g_plugins[i].table.name, e.table.name) == 0) {
      spr__err(err, errsz, "a different plugin named '%s' is already registered", e.table.name);
      return SPR_ERR_PLUGIN;
    }
  if (g_nplugins == MAX_PLUGINS) {
    spr__err(err, errsz, "too many plugins (%d)", MAX_PLUGINS);
    return SPR_ERR_PLUGIN;
  }
  g_plugins[g_nplugins] = e;
  if (out) *out = &g_plugins[g_nplugins].table;
  g_nplugins++;
  return SPR_OK;
}

static void register_builtins(void) {
  int n = 0;
  const sprActuatorPlugin* const* b = spr__builtin_plugins(&n);
  pthread_mutex_lock(&g_lock);
  for (int i = 0; i < n; i++) {
    char err[SPR_ERROR_SIZE];
    if (register_locked(b[i], NULL, err, sizeof err) != SPR_OK) spr__log(SPR_LOG_ERROR, "built-in plugin: %s", err);
  }
  pthread_mutex_unlock(&g_lock);
}

static sprStatus register_plugin(const sprActuatorPlugin* plugin, const sprActuatorPlugin** out, char* err,
                                 size_t errsz) {
  pthread_once(&g_once, register_builtins);
  pthread_mutex_lock(&g_lock);
  sprStatus st = register_locked(plugin, out, err, errsz);
  pthread_mutex_unlock(&g_lock);
  return st;
}

sprStatus spr_plugin_register(const sprActuatorPlugin* plugin, char* err, size_t errsz) {
  return register_plugin(plugin, NULL, err, errsz);
}

sprStatus spr_plugin_load(const char* path, const sprActuatorPlugin** out, char* err, size_t errsz) {
  if (out) *out = NULL;
  if (!path || !path[0]) {
    spr__err(err, errsz, "plugin path is empty");
    return SPR_ERR_PLUGIN;
  }
  // a bare file name would search the system paths; make it relative to the working directory
  char buf[4096];
  if (!strchr(path, '/')) {
    snprintf(buf, sizeof buf, "./%s", path);
    path = buf;
  }
  void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    spr__err(err, errsz, "cannot load plugin '%s': %s", path, e ? e : "unknown error");
    return SPR_ERR_PLUGIN;
  }
  void* sym = dlsym(h, "spr_plugin_entry");
  if (!sym) {
    spr__err(err, errsz,
             "'%s' is not a sprung plugin: it exports no spr_plugin_entry function (declare it with "
             "SPR_PLUGIN_EXPORT)",
             path);
    dlclose(h);
    return SPR_ERR_PLUGIN;
  }
  sprPluginEntryFn entry;
  memcpy(&entry, &sym, sizeof entry);
  const sprActuatorPlugin* p = entry();
  char msg[384];
  const sprActuatorPlugin* reg = NULL;
  sprStatus st = register_plugin(p, &reg, msg, sizeof msg);
  if (st != SPR_OK) {
    spr__err(err, errsz, "%s: %s", path, msg);
    dlclose(h);
    return st;
  }
  if (out) *out = reg;
  return SPR_OK; // the handle stays open: the callbacks and strings live in the library
}

const sprActuatorPlugin* spr_plugin_find(const char* name) {
  pthread_once(&g_once, register_builtins);
  if (!name) return NULL;
  const sprActuatorPlugin* r = NULL;
  pthread_mutex_lock(&g_lock);
  for (int i = 0; i < g_nplugins && !r; i++)
    if (strcmp(g_plugins[i].table.name, name) == 0) r = &g_plugins[i].table;
  pthread_mutex_unlock(&g_lock);
  return r;
}

int spr_plugin_count(void) {
  pthread_once(&g_once, register_builtins);
  pthread_mutex_lock(&g_lock);
  int n = g_nplugins;
  pthread_mutex_unlock(&g_lock);
  return n;
}

const sprActuatorPlugin* spr_plugin_at(int i) {
  pthread_once(&g_once, register_builtins);
  pthread_mutex_lock(&g_lock);
  const sprActuatorPlugin* p = i >= 0 && i < g_nplugins ? &g_plugins[i].table : NULL;
  pthread_mutex_unlock(&g_lock);
  return p;
}

int spr_plugin_param_index(const sprActuatorPlugin* plugin, const char* name) {
  if (!plugin || !name) return SPR_NONE;
  for (int k = 0; k < plugin->nparam; k++)
    if (strcmp(plugin->params[k].name, name) == 0) return k;
  return SPR_NONE;
}

// ---------------------------------------------------------------- instances

// ---- per-instance scratch (sprActuatorContext.user): one block per data, allocated with it

static size_t user_align(size_t n) {
  const size_t A = _Alignof(max_align_t);
  return (n + A - 1) / A * A;
}

static void* user_of(const sprModel* m, const sprData* d, int a) {
  const struct sprDataPriv* p = d->priv;
  return m->act_plugin[a]->instance_size ? p->act_user + p->act_useradr[a] : NULL;
}

// what every phase sees of instance a (q and qd are filled from the data)
static inline sprActuatorContext make_ctx(const sprModel* m, const sprData* d, int a, double* q, double* qd) {
  const struct sprModelPriv* mp = m->priv;
  const int nj = m->act_njoint[a];
  const int* jnt = m->act_joint + SPR_ACT_MAXJOINT * a;
  for (int k = 0; k < nj; k++) {
    q[k] = d->q[m->jnt_qadr[jnt[k]]];
    qd[k] = d->qd[m->jnt_dadr[jnt[k]]];
  }
  return (sprActuatorContext){
      .plugin = m->act_plugin[a],
      .t = d->time,
      .njoint = nj,
      .joint = &mp->act_jinfo[SPR_ACT_MAXJOINT * a],
      .q = q,
      .qd = qd,
      .p = m->act_param + m->act_paramadr[a],
      .table = mp->act_table[a],
      .ntable = mp->act_ntable[a],
      .ref = mp->act_ref[a],
      .ref_user = mp->act_ref_user[a],
      .user = user_of(m, d, a),
  };
}

int spr__actuators_data_alloc(const sprModel* m, sprData* d) {
  struct sprDataPriv* p = d->priv;
  const size_t na = m->nact ? (size_t)m->nact : 1;
  size_t total = 0;
  p->act_useradr = calloc(na, sizeof(size_t));
  p->act_io = calloc(na, sizeof *p->act_io);
  p->act_qqd = calloc(na * 2 * SPR_ACT_MAXJOINT, sizeof(double));
  if (!p->act_useradr || !p->act_io || !p->act_qqd) return -1;
  for (int a = 0; a < m->nact; a++) {
    p->act_useradr[a] = total;
    total += user_align(m->act_plugin[a]->instance_size);
  }
  p->act_usersize = total;
  p->act_user = total ? calloc(1, total) : NULL;
  if (total && !p->act_user) return -1;
  for (int a = 0; a < m->nact; a++) {
    double* q = p->act_qqd + 2 * SPR_ACT_MAXJOINT * a;
    p->act_io[a] = (sprActuatorCompute){
        .ctx = make_ctx(m, d, a, q, q + SPR_ACT_MAXJOINT),
        .x = d->x + m->act_xadr[a],
        .xd = d->xd + m->act_xadr[a],
        .s = d->s + m->act_sadr[a],
        .xdd = d->xdd + m->act_xadr[a],
        .sd = d->sd + m->act_sadr[a],
        .out = &d->act[a],
    };
  }
  return 0;
}

void spr__actuators_data_free(struct sprDataPriv* p) {
  free(p->act_user);
  free(p->act_useradr);
  free(p->act_io);
  free(p->act_qqd);
}

void spr__actuators_data_copy(struct sprDataPriv* dst, const struct sprDataPriv* src) {
  if (src->act_usersize) memcpy(dst->act_user, src->act_user, src->act_usersize);
}

// x[0 .. n) = 0 for the one or two coordinates most plugins have, without a call to memset
static inline void zero_few(double* x, int n) {
  if (n > 2) {
    memset(x, 0, (size_t)n * sizeof(double));
    return;
  }
  if (n > 0) x[0] = 0;
  if (n > 1) x[1] = 0;
}

void spr__actuators_compute(const sprModel* m, sprData* d, sprRates* r) {
  struct sprDataPriv* dp = d->priv;
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorPlugin* p = m->act_plugin[a];
    sprActuatorCompute* io = &dp->act_io[a];
    double* q = dp->act_qqd + 2 * SPR_ACT_MAXJOINT * a;
    const int nj = m->act_njoint[a];
    const int* jnt = m->act_joint + SPR_ACT_MAXJOINT * a;
    for (int k = 0; k < nj; k++) {
      q[k] = d->q[m->jnt_qadr[jnt[k]]];
      q[SPR_ACT_MAXJOINT + k] = d->qd[m->jnt_dadr[jnt[k]]];
    }
    io->ctx.t = d->time;
    sprActuatorTelemetry* t = &d->act[a];
    memset(t, 0, sizeof *t);
    t->tau_gearbox = t->tau_motor = NAN;
    zero_few(io->xdd, p->ncoord);
    zero_few(io->sd, p->nstate);
    p->compute(io);
    for (int k = 0; k < nj; k++) d->qfrc_actuator[m->jnt_dadr[jnt[k]]] += t->tau[k];
    r->P_motor += t->P_motor;
    r->D_actuator += t->P_dissipated;
    r->E_actuator += t->E_elastic;
    r->K_internal += t->E_kinetic;
  }
}

void spr__actuators_post(const sprModel* m, sprData* d) {
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorPlugin* p = m->act_plugin[a];
    if (!p->post) continue;
    double q[SPR_ACT_MAXJOINT], qd[SPR_ACT_MAXJOINT], qdd[SPR_ACT_MAXJOINT];
    const int* jnt = m->act_joint + SPR_ACT_MAXJOINT * a;
    for (int k = 0; k < m->act_njoint[a]; k++) qdd[k] = d->qdd[m->jnt_dadr[jnt[k]]];
    const sprActuatorPost io = {
        .ctx = make_ctx(m, d, a, q, qd),
        .x = d->x + m->act_xadr[a],
        .xd = d->xd + m->act_xadr[a],
        .s = d->s + m->act_sadr[a],
        .qdd = qdd,
        .xdd = d->xdd + m->act_xadr[a],
        .out = &d->act[a],
    };
    p->post(&io);
  }
}

int spr__actuators_init(const sprModel* m, sprData* d, char* err, size_t errsz) {
  memset(d->x, 0, (size_t)m->nx * sizeof(double));
  memset(d->xd, 0, (size_t)m->nx * sizeof(double));
  memset(d->xdd, 0, (size_t)m->nx * sizeof(double));
  memset(d->s, 0, (size_t)m->ns * sizeof(double));
  memset(d->sd, 0, (size_t)m->ns * sizeof(double));
  struct sprDataPriv* dp = d->priv;
  if (dp->act_usersize) memset(dp->act_user, 0, dp->act_usersize);
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorPlugin* p = m->act_plugin[a];
    if (!p->init) continue;
    double q[SPR_ACT_MAXJOINT], qd[SPR_ACT_MAXJOINT];
    const sprActuatorInit io = {
        .ctx = make_ctx(m, d, a, q, qd),
        .x = d->x + m->act_xadr[a],
        .xd = d->xd + m->act_xadr[a],
        .s = d->s + m->act_sadr[a],
    };
    p->init(&io);
    for (int k = 0; k < p->ncoord; k++)
      if (!isfinite(io.x[k]) || !isfinite(io.xd[k])) {
        spr__err(err, errsz, "actuator '%s': init gave a non-finite internal coordinate", m->act_name[a]);
        return -1;
      }
  }
  return 0;
}

// ---------------------------------------------------------------- time-step estimate

// Fastest vibration an actuator introduces, from finite differences of its torques and internal
// accelerations about the initial state: joint stiffness over the DOF's inertia, internal
// stiffness directly, and the matching damping rates. Plugins need not declare anything.
double spr__actuators_max_frequency(const sprModel* m, const double* Mdiag, const char** which) {
  enum { MAXC = 16 };
  double wmax = 0;
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorPlugin* p = m->act_plugin[a];
    if (p->ncoord > MAXC || p->nstate > MAXC) continue;
    const struct sprModelPriv* mp = m->priv;
    double q[SPR_ACT_MAXJOINT] = {0}, qd[SPR_ACT_MAXJOINT] = {0};
    double x[MAXC] = {0}, xd[MAXC] = {0}, s[MAXC] = {0}, xdd[MAXC], sd[MAXC];
    sprActuatorTelemetry t0, t1;
    // no data exists here: the plugin's scratch is a temporary block (not in the step loop)
    void* user = p->instance_size ? calloc(1, p->instance_size) : NULL;
    if (p->instance_size && !user) continue;
    const sprActuatorContext ctx = {
        .plugin = p,
        .njoint = m->act_njoint[a],
        .joint = &mp->act_jinfo[SPR_ACT_MAXJOINT * a],
        .q = q,
        .qd = qd,
        .p = m->act_param + m->act_paramadr[a],
        .table = mp->act_table[a],
        .ntable = mp->act_ntable[a],
        .ref = mp->act_ref[a],
        .ref_user = mp->act_ref_user[a],
        .user = user,
    };
    for (int k = 0; k < ctx.njoint; k++) q[k] = ctx.joint[k].q0;
    if (p->init) p->init(&(const sprActuatorInit){.ctx = ctx, .x = x, .xd = xd, .s = s});
    sprActuatorCompute io = {.ctx = ctx, .x = x, .xd = xd, .s = s, .xdd = xdd, .sd = sd, .out = &t0};
    double xdd0[MAXC];
    memset(&t0, 0, sizeof t0);
    p->compute(&io);
    memcpy(xdd0, xdd, sizeof xdd0);
    const double eps = 1e-6;
    io.out = &t1;
    for (int k = 0; k < ctx.njoint; k++) {
      double I = Mdiag[m->jnt_dadr[m->act_joint[SPR_ACT_MAXJOINT * a + k]]];
      if (!(I > 0)) continue;
      double* vars[2] = {&q[k], &qd[k]};
      for (int v = 0; v < 2; v++) {
        double keep = *vars[v];
        *vars[v] += eps;
        memset(&t1, 0, sizeof t1);
        p->compute(&io);
        *vars[v] = keep;
        double g = fabs(t1.tau[k] - t0.tau[k]) / eps;
        double w = v == 0 ? sqrt(g / I) : 0.5 * g / I;
        if (w > wmax && isfinite(w)) {
          wmax = w;
          if (which) *which = m->act_name[a];
        }
      }
    }
    for (int i = 0; i < p->ncoord; i++) {
      double* vars[2] = {&x[i], &xd[i]};
      for (int v = 0; v < 2; v++) {
        double keep = *vars[v];
        *vars[v] += eps;
        memset(&t1, 0, sizeof t1);
        p->compute(&io);
        *vars[v] = keep;
        double g = fabs(xdd[i] - xdd0[i]) / eps;
        double w = v == 0 ? sqrt(g) : 0.5 * g;
        if (w > wmax && isfinite(w)) {
          wmax = w;
          if (which) *which = m->act_name[a];
        }
      }
    }
    free(user);
  }
  return wmax;
}

// ---------------------------------------------------------------- rendered stiffness

// The stiffness an actuator renders at a state (sprung.h), by central differences of its
// compute() over the joint positions, with the same context the step gives it.
sprStatus spr_actuator_stiffness(const sprModel* m, sprData* d, int a, double* K) {
  if (!m || !d || !K)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_actuator_stiffness: %s is NULL", !m ? "model" : !d ? "data" : "K");
  if (a < 0 || a >= m->nact)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_actuator_stiffness: actuator id %d is out of range (model '%s' has %d)",
                     a, m->name, m->nact);
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  const sprActuatorPlugin* p = m->act_plugin[a];
  enum { MAXC = 64 };
  if (p->ncoord > MAXC || p->nstate > MAXC)
    return SPR__FAIL(d, SPR_ERR_INVALID,
                     "spr_actuator_stiffness: actuator '%s' has more than %d internal coordinates or states",
                     m->act_name[a], MAXC);
  double q[SPR_ACT_MAXJOINT], qd[SPR_ACT_MAXJOINT], xdd[MAXC], sd[MAXC];
  const int nj = m->act_njoint[a];
  sprActuatorCompute io = {
      .ctx = make_ctx(m, d, a, q, qd),
      .x = d->x + m->act_xadr[a],
      .xd = d->xd + m->act_xadr[a],
      .s = d->s + m->act_sadr[a],
      .xdd = xdd, // scratch: the data's derivatives are not touched
      .sd = sd,
  };
  sprActuatorTelemetry tp, tm;
  const double eps = 1e-6;
  for (int j = 0; j < nj; j++) {
    const double keep = q[j];
    q[j] = keep + eps;
    memset(&tp, 0, sizeof tp);
    io.out = &tp;
    p->compute(&io);
    q[j] = keep - eps;
    memset(&tm, 0, sizeof tm);
    io.out = &tm;
    p->compute(&io);
    q[j] = keep;
    for (int i = 0; i < nj; i++) K[i * nj + j] = -(tp.tau[i] - tm.tau[i]) / (2 * eps);
  }
  return SPR_OK;
}
