/* sprung — engine/compile.c: spec -> immutable model. Checks the tree (one root, no cycles,
 * every parent present), orders bodies parents-first, lays out coordinates, resolves actuator
 * parameters and picks the time step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "contact_priv.h"
#include "mathx.h"
#include "sprung/xmacro.h"

#define ALLOC(ptr, n) \
  do { \
    (ptr) = spr__arena_alloc(&priv->arena, (size_t)((n) > 0 ? (n) : 1) * sizeof(*(ptr))); \
    if (!(ptr)) goto nomem; \
  } while (0)

static const char* intern(sprArena* a, const char* s) {
  size_t n = strlen(s) + 1;
  char* c = spr__arena_alloc(a, n);
  if (c) memcpy(c, s, n);
  return c;
}

void spr_model_free(sprModel* m) {
  if (!m) return;
  if (m->priv) {
    spr__geom_model_free(m->priv->cgeom);
    spr__arena_free(&m->priv->arena);
    free(m->priv);
  }
  free(m);
}

sprModel* spr_compile(const sprSpec* s, char* err, size_t errsz) {
  if (!s) {
    spr__err(err, errsz, "spec is NULL");
    return NULL;
  }
  if (spr__validate_spec(s, err, errsz)) return NULL; // fields may have been edited through pointers
  int nb = s->nbody;
  int* parent_joint = malloc((size_t)nb * sizeof(int)); // spec joint whose child is body b
  int* order = malloc((size_t)nb * sizeof(int));        // model index -> spec body
  int* newidx = malloc((size_t)nb * sizeof(int));       // spec body -> model index
  int* stack = malloc((size_t)nb * sizeof(int));
  sprModel* m = calloc(1, sizeof *m);
  struct sprModelPriv* priv = calloc(1, sizeof *priv);
  if (!parent_joint || !order || !newidx || !stack || !m || !priv) {
    free(parent_joint);
    free(order);
    free(newidx);
    free(stack);
    free(m);
    free(priv);
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  m->priv = priv;
  priv->backend = s->opt.backend == SPR_BACKEND_NATIVE ? &spr__native_backend : &spr__bullet_backend;

  // ---- the tree: exactly one body without a parent joint, no cycles
  for (int b = 0; b < nb; b++) parent_joint[b] = -1;
  for (int j = 0; j < s->njoint; j++) parent_joint[s->joint[j].child] = j;
  int root = -1;
  for (int b = 0; b < nb; b++) {
    if (parent_joint[b] >= 0) continue;
    if (root >= 0) {
      spr__err(err, errsz, "links '%s' and '%s' both have no parent joint: a model has exactly one root link",
               s->body[root].name, s->body[b].name);
      goto fail;
    }
    root = b;
  }
  if (root < 0) {
    // every body has a parent, so there is a cycle; walking up nb times lands on it
    int c = 0;
    for (int k = 0; k < nb; k++) c = s->joint[parent_joint[c]].parent;
    spr__err(err, errsz, "joint '%s' is on a cycle: a model must be a tree", s->joint[parent_joint[c]].name);
    goto fail;
  }
  // ---- depth-first order, children in joint order, so each subtree is contiguous; O(n) with
  // child lists. A body the walk from the root does not reach hangs on a cycle.
  {
    int* first = malloc((size_t)nb * sizeof(int)); // first child joint of body b, then next sibling
    int* next = malloc((size_t)(s->njoint + 1) * sizeof(int));
    if (!first || !next) {
      free(first);
      free(next);
      goto nomem;
    }
    for (int b = 0; b < nb; b++) first[b] = -1;
    for (int j = s->njoint - 1; j >= 0; j--) {
      next[j] = first[s->joint[j].parent];
      first[s->joint[j].parent] = j;
    }
    for (int b = 0; b < nb; b++) newidx[b] = -1;
    int n = 0, top = 0;
    stack[top++] = root;
    while (top > 0) {
      int b = stack[--top];
      if (newidx[b] >= 0) continue;
      order[n] = b;
      newidx[b] = n++;
      // push children in reverse joint order so the first joint's child comes first
      int cnt = 0;
      for (int j = first[b]; j >= 0; j = next[j]) cnt++;
      int base = top;
      top += cnt;
      for (int j = first[b], k = 0; j >= 0; j = next[j], k++) stack[base + cnt - 1 - k] = s->joint[j].child;
    }
    free(first);
    free(next);
    if (n < nb) {
      int c = 0;
      while (newidx[c] >= 0) c++;
      for (int k = 0; k < nb; k++) c = s->joint[parent_joint[c]].parent; // lands on the cycle
      spr__err(err, errsz, "joint '%s' is on a cycle: a model must be a tree", s->joint[parent_joint[c]].name);
      goto fail;
    }
  }

  // ---- sizes, then every array of the model from the lists (sprung/xmacro.h, internal.h)
  const int nbody = nb, njoint = nb, ncontact = s->ncontact, nact = s->nact;
  const sprRootInfo* rootinfo = &spr__root_info[s->root.type];
  int nq = rootinfo->nq, nv = rootinfo->nv, nparam = 0;
  for (int i = 1; i < nb; i++) nq += s->joint[parent_joint[order[i]]].type != SPR_JOINT_FIXED; // 1 each
  nv += nq - rootinfo->nq;
  for (int a = 0; a < nact; a++) nparam += s->act[a].plugin->nparam;
  priv->npresc = 0;
  for (int j = 0; j < s->njoint; j++)
    if (s->presc_fn[j]) priv->npresc++;
  if (priv->npresc > SPR__MAX_PRESCRIBED) {
    spr__err(err, errsz, "at most %d joints may be prescribed (%d are)", SPR__MAX_PRESCRIBED, priv->npresc);
    goto fail;
  }
  const int npresc = priv->npresc;
#define X(type, name, rows, cols) type* name;
  SPR_MODEL_ARRAYS(X)
#undef X
#define X(type, name, rows, cols) ALLOC(name, (rows) * (cols));
  SPR_MODEL_ARRAYS(X)
#undef X
#define X(type, name, rows, cols) ALLOC(priv->name, (rows) * (cols));
  SPR__MODEL_PRIV_ARRAYS(X)
#undef X

  m->nbody = m->njoint = nb;
  m->root_type = s->root.type;
  m->opt = s->opt;
  m->name = intern(&priv->arena, s->name ? s->name : "model");
  if (!m->name) goto nomem;

  int qadr = 0, dadr = 0;
  double total_mass = 0;
  for (int i = 0; i < nb; i++) {
    const sprBodyDef* bd = &s->body[order[i]];
    body_name[i] = intern(&priv->arena, bd->name);
    if (!body_name[i]) goto nomem;
    body_mass[i] = bd->mass;
    total_mass += bd->mass;
    v3_copy(body_com + 3 * i, bd->com);
    const double* I = bd->inertia;
    double Ib[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
    memcpy(body_inertia + 9 * i, Ib, sizeof Ib);
    if (i == 0) {
      body_parent[0] = -1;
      jnt_name[0] = intern(&priv->arena, s->root.name);
      if (!jnt_name[0]) goto nomem;
      jnt_type[0] = SPR_JOINT_FIXED;
      jnt_nq[0] = rootinfo->nq;
      jnt_nv[0] = rootinfo->nv;
      v3_copy(jnt_pos, s->root.pos);
      m3_from_rpy(jnt_rot, s->root.rpy);
      double n = v3_norm(s->root.axis);
      if (n > 0) v3_scale(jnt_axis, s->root.axis, 1.0 / n);
      if (s->root.type == SPR_ROOT_FLOATING) {
        // floating coordinates are the absolute world pose; the origin only shifts q0 (below)
        memset(jnt_pos, 0, 3 * sizeof(double));
        m3_identity(jnt_rot);
      }
    } else {
      const sprJointDef* jd = &s->joint[parent_joint[order[i]]];
      body_parent[i] = newidx[jd->parent];
      jnt_name[i] = intern(&priv->arena, jd->name);
      if (!jnt_name[i]) goto nomem;
      jnt_type[i] = jd->type;
      jnt_nq[i] = jnt_nv[i] = jd->type == SPR_JOINT_FIXED ? 0 : 1;
      v3_copy(jnt_pos + 3 * i, jd->pos);
      m3_from_rpy(jnt_rot + 9 * i, jd->rpy);
      if (jd->type != SPR_JOINT_FIXED) v3_scale(jnt_axis + 3 * i, jd->axis, 1.0 / v3_norm(jd->axis));
      jnt_limited[i] = jd->limited && jd->type != SPR_JOINT_FIXED;
      jnt_range[2 * i] = jd->lower;
      jnt_range[2 * i + 1] = jd->upper;
      jnt_limit_k[i] = jd->limit_stiffness;
      jnt_limit_c[i] = jd->limit_damping;
      jnt_stiffness[i] = jd->stiffness;
      jnt_rest[i] = jd->rest;
      jnt_damping[i] = jd->damping;
    }
    jnt_qadr[i] = qadr;
    jnt_dadr[i] = dadr;
    qadr += jnt_nq[i];
    dadr += jnt_nv[i];
  }
  m->nq = nq;
  m->nv = nv;
  m->total_mass = total_mass;

  // ---- massless frames: welded, or moving something that has mass (else the joint has no inertia)
  {
    double* sub;
    ALLOC(sub, nb);
    for (int i = nb - 1; i >= 0; i--) {
      sub[i] += body_mass[i];
      if (i > 0) sub[body_parent[i]] += sub[i];
    }
    for (int i = 0; i < nb; i++) {
      if (body_mass[i] > 0) continue;
      if (i == 0 && s->root.type != SPR_ROOT_FIXED) {
        spr__err(err, errsz,
                 "root body '%s' has no mass but its root joint lets it move: give it a mass, "
                 "or make a body with mass the root",
                 body_name[0]);
        goto fail;
      }
      if (i > 0 && jnt_type[i] != SPR_JOINT_FIXED && !(sub[i] > 0)) {
        spr__err(err, errsz,
                 "body '%s' has no mass and nothing attached below it has: joint '%s' moves no inertia "
                 "(give the body a mass, or make the joint fixed)",
                 body_name[i], jnt_name[i]);
        goto fail;
      }
    }
    if (!(total_mass > 0)) {
      spr__err(err, errsz, "no body has mass");
      goto fail;
    }
  }

  // ---- initial state, names and per-coordinate maps
  for (int i = 0; i < nb; i++) {
    for (int k = 0; k < jnt_nq[i]; k++) q_joint[jnt_qadr[i] + k] = i;
    for (int k = 0; k < jnt_nv[i]; k++) dof_joint[jnt_dadr[i] + k] = i;
    if (i > 0 && jnt_nq[i] == 1) {
      const sprJointDef* jd = &s->joint[parent_joint[order[i]]];
      q0[jnt_qadr[i]] = jd->q0;
      qd0[jnt_dadr[i]] = jd->qd0;
      dof_armature[jnt_dadr[i]] = jd->armature;
      q_name[jnt_qadr[i]] = jnt_name[i];
      dof_name[jnt_dadr[i]] = jnt_name[i];
    }
  }
  {
    char buf[256];
    for (int k = 0; k < jnt_nq[0]; k++) {
      snprintf(buf, sizeof buf, "%s%s", jnt_name[0], rootinfo->qsuffix[k]);
      if (!(q_name[k] = intern(&priv->arena, buf))) goto nomem;
      q0[k] = s->root.q0[k];
    }
    for (int k = 0; k < jnt_nv[0]; k++) {
      snprintf(buf, sizeof buf, "%s%s", jnt_name[0], rootinfo->vsuffix[k]);
      if (!(dof_name[k] = intern(&priv->arena, buf))) goto nomem;
      qd0[k] = s->root.qd0[k];
    }
    if (s->root.type == SPR_ROOT_FLOATING) {
      // absolute initial pose = origin (pos, rpy) composed with the given q0
      double R0[9], q0r[4], qo[4], pw[3];
      m3_from_rpy(R0, s->root.rpy);
      m3_to_quat(qo, R0);
      double qg[4] = {s->root.q0[3], s->root.q0[4], s->root.q0[5], s->root.q0[6]};
      quat_normalize(qg);
      quat_mul(q0r, qo, qg);
      quat_normalize(q0r);
      m3_mulv(pw, R0, s->root.q0);
      v3_add(q0, s->root.pos, pw);
      memcpy(q0 + 3, q0r, sizeof q0r);
    }
  }

  // ---- contacts
  m->ncontact = ncontact;
  for (int c = 0; c < ncontact; c++) {
    const sprContactDef* cd = &s->contact[c];
    if (!(con_name[c] = intern(&priv->arena, cd->name))) goto nomem;
    con_body[c] = newidx[cd->body];
    v3_copy(con_pos + 3 * c, cd->pos);
    con_radius[c] = cd->radius;
    con_params[c] = cd->params;
  }
  m->ground = s->ground;
  // link geoms and terrain (contact/collision.c); the message names the geom or file
  if (spr__geom_compile(s, m, newidx, err, errsz)) goto fail;

  // ---- actuators: resolve parameters, check them, lay out internal states, add armature
  int paramadr = 0, nx = 0, ns = 0;
  m->nact = nact;
  for (int a = 0; a < nact; a++) {
    const sprSpecActuator* sa = &s->act[a];
    const sprActuatorPlugin* p = sa->plugin;
    if (!(act_name[a] = intern(&priv->arena, sa->name))) goto nomem;
    act_plugin[a] = p;
    act_njoint[a] = sa->njoint;
    act_paramadr[a] = paramadr;
    for (int k = 0; k < SPR_ACT_MAXJOINT; k++) {
      int mj = k < sa->njoint ? newidx[s->joint[sa->joint[k]].child] : -1;
      act_joint[SPR_ACT_MAXJOINT * a + k] = mj;
      sprJointInfo* ji = &priv->act_jinfo[SPR_ACT_MAXJOINT * a + k];
      if (mj >= 0) {
        ji->name = jnt_name[mj];
        ji->prismatic = jnt_type[mj] == SPR_JOINT_PRISMATIC;
        ji->q0 = q0[jnt_qadr[mj]];
      }
    }
    // every required parameter not set, named in one message (not one per attempt)
    int nmissing = 0, first = -1;
    for (int k = 0; k < p->nparam; k++) {
      if (isnan(sa->param[k]) && nmissing++ == 0) first = k;
      act_param[paramadr + k] = sa->param[k];
    }
    if (nmissing == 1) {
      spr__err(err, errsz, "actuator '%s': required parameter '%s' (%s) is not set", sa->name, p->params[first].name,
               p->params[first].doc);
      goto fail;
    }
    if (nmissing > 1) {
      char list[768];
      size_t len = 0;
      for (int k = 0, i = 0; k < p->nparam && len < sizeof list; k++)
        if (isnan(sa->param[k]))
          len += (size_t)snprintf(list + len, sizeof list - len, "%s'%s' (%s)", i++ ? ", " : "", p->params[k].name,
                                  p->params[k].doc);
      spr__err(err, errsz, "actuator '%s': %d required parameters are not set: %s", sa->name, nmissing, list);
      goto fail;
    }
    char msg[256] = "";
    if (p->validate &&
        p->validate(act_param + paramadr, sa->njoint, &priv->act_jinfo[SPR_ACT_MAXJOINT * a], msg, sizeof msg)) {
      spr__err(err, errsz, "actuator '%s' (%s): %s", sa->name, p->name, msg);
      goto fail;
    }
    if (p->armature) {
      double arm[SPR_ACT_MAXJOINT] = {0};
      p->armature(act_param + paramadr, sa->njoint, &priv->act_jinfo[SPR_ACT_MAXJOINT * a], arm);
      for (int k = 0; k < sa->njoint; k++) {
        if (!(arm[k] >= 0) || !isfinite(arm[k])) {
          spr__err(err, errsz, "actuator '%s': armature %g is not a non-negative number", sa->name, arm[k]);
          goto fail;
        }
        dof_armature[jnt_dadr[act_joint[SPR_ACT_MAXJOINT * a + k]]] += arm[k];
      }
    }
    if (sa->ntable > 0) {
      double* t;
      ALLOC(t, sa->ntable);
      memcpy(t, sa->table, (size_t)sa->ntable * sizeof(double));
      priv->act_table[a] = t;
      priv->act_ntable[a] = sa->ntable;
    }
    priv->act_ref[a] = sa->ref;
    priv->act_ref_user[a] = sa->ref_user;
    act_xadr[a] = nx;
    act_sadr[a] = ns;
    nx += p->ncoord;
    ns += p->nstate;
    paramadr += p->nparam;
  }
  m->nx = nx;
  m->ns = ns;

  // ---- armature DOFs (corrected exactly in the step, see step.c)
  priv->narm = 0;
  for (int k = 0; k < nv; k++)
    if (dof_armature[k] > 0) priv->narm++;
  for (int k = 0, n = 0; k < nv; k++)
    if (dof_armature[k] > 0) priv->arm_dof[n++] = k;

  // ---- the DOF tree: M_ij != 0 only if one of i, j is an ancestor of the other along it (the
  // root's DOFs form a chain), so step.c's factorisation of M keeps M's sparsity
  for (int k = 0; k < jnt_nv[0]; k++) priv->dof_parent[k] = k - 1;
  for (int i = 1; i < nb; i++) {
    if (!jnt_nv[i]) continue;
    int a = body_parent[i];
    while (a > 0 && !jnt_nv[a]) a = body_parent[a];
    priv->dof_parent[jnt_dadr[i]] = a > 0 ? jnt_dadr[a] : jnt_nv[0] - 1;
  }

  // ---- prescribed joints (counted above)
  for (int i = 1, n = 0; i < nb; i++) {
    int sj = parent_joint[order[i]];
    if (!s->presc_fn[sj]) continue;
    priv->presc_dof[n] = jnt_dadr[i];
    priv->presc_fn[n] = s->presc_fn[sj];
    priv->presc_user[n++] = s->presc_user[sj];
  }

  // state stamp: time, q, qd, x, xd, s and the applied inputs
  priv->nstamp = 1 + nq + nv + 2 * nx + ns + nv + 6 * nb;

  // ---- publish
#define X(type, name, rows, cols) m->name = name;
  SPR_MODEL_ARRAYS(X)
#undef X

  // ---- the bodies welded by fixed joints, merged for the backends (engine/fuse.c)
  spr__fuse_plan(m);
  priv->planar = spr__model_planar(m);

  // ---- meshes and joint couplings (engine/couplings.c)
  if (spr__compile_geom(s, m, newidx, err, errsz)) goto fail;

  // ---- the path of the armature, prescribed and coupling corrections (engine/step.c), by their
  // cost per evaluation measured with bench/bench_dense (revolute chains and four-limb floating
  // trees, nv 6..102, k = 1..nv corrected DOFs; the rule picked the faster path in all but a 1 % tie):
  //   backend columns:  k passes of O(nv), about 0.05 us x nv each on the bench machine;
  //   factored M:       CRBA + factor + solves, about 0.06 us x nv + 1.7 ns x F, with
  //                     F = sum over DOFs of depth^2 / 2 the factorisation's multiply-adds.
  // So one corrected DOF always stays with the backend (its column is cheaper than the CRBA);
  // long chains stay with it until k is large (F grows as nv^3 / 6). The joint couplings'
  // rows (URDF <mimic>) are the model's and solved at every evaluation (engine/constraints.c):
  // their columns, one per DOF a coupling names, count too; a backend that applies M^-1 to a
  // vector (the native one) solves them with one O(nv) pass per row plus one for the
  // correction, measured at about a quarter of a column each (nao, 17 couplings: 9 us a step
  // for 18 passes, 42 DOFs), against the factored path's CRBA, factor and sparse products along
  // the couplings' paths. Point constraints added at run time are a run's, not the model's.
  {
    int k = priv->narm + priv->npresc;
    double rows = 0; // the native rows' passes, in columns
    if (priv->ncouple > 0 && !priv->backend->minv_apply) {
      int* named = calloc((size_t)nv + 1, sizeof(int));
      if (!named) goto nomem;
      for (int c = 0; c < 2 * priv->ncouple; c++) named[priv->couple_dof[c]] = 1;
      for (int j = 0; j < nv; j++) k += named[j] && !(dof_armature[j] > 0); // armature DOFs counted above
      free(named);
    } else if (priv->ncouple > 0) {
      rows = 0.25 * (priv->ncouple + 1);
    }
    double F = 0;
    for (int j = 0; j < nv; j++) {
      int depth = 0;
      for (int a = j; a >= 0; a = priv->dof_parent[a]) depth++;
      F += 0.5 * depth * depth;
    }
    priv->dense_minv = (k > 0 || rows > 0) && 1.2 * nv + 0.034 * F < (k + rows) * nv;
    // Follower elimination (engine/constraints.c) replaces the backend's forward dynamics and
    // the rows by a CRBA and a Newton-Euler pass on the evaluated poses and a factorisation of
    // the reduced G^T M G: about 1.9 nv + 0.034 F_r in the units above (F_r its elimination
    // tree's multiply-adds), against the forward-dynamics pass (about 1.5 nv native, 3.5 nv
    // Bullet) plus the cheaper of the two ways above. Fitted to bench/bench_dense's couplings
    // table (chains and four-limb trees, nv 6..102, 1 to nv/3 couplings, both backends): short
    // and branched models and many couplings take it, long chains with few couplings keep
    // the rows (their CRBA and factor grow as nv^2 and nv^3).
    if (priv->nred > 0) {
      const double fd = priv->backend->minv_apply ? 1.5 : 3.5;
      const double old = fd * nv + fmin(1.2 * nv + 0.034 * F, (k + rows) * nv);
      priv->reduced = 1.9 * nv + 0.034 * priv->red_flops < old;
    }
  }

  // ---- automatic limit gains: a 50 Hz, critically damped one-sided spring on the joint's inertia
  {
    double* Md = calloc((size_t)nv + 1, sizeof(double));
    int ok = Md && spr__mass_diag(m, q0, Md) == 0;
    for (int i = 1; ok && i < nb; i++) {
      if (!jnt_limited[i] || jnt_limit_k[i] > 0) continue;
      const double w = 2 * M_PI * 50.0, I = Md[jnt_dadr[i]];
      jnt_limit_k[i] = I * w * w;
      if (jnt_limit_c[i] == 0) jnt_limit_c[i] = 2.0 * I * w;
    }
    free(Md);
    if (!ok) goto nomem;
  }

  // ---- time step
  m->timestep_suggested = spr_suggest_timestep(m, priv->timestep_reason, sizeof priv->timestep_reason);
  if (m->opt.timestep <= 0) m->opt.timestep = m->timestep_suggested;
  if (spr__divergence_setup(m)) goto nomem;

  free(parent_joint);
  free(order);
  free(newidx);
  free(stack);
  return m;

nomem:
  spr__err(err, errsz, "out of memory");
fail:
  free(parent_joint);
  free(order);
  free(newidx);
  free(stack);
  spr_model_free(m);
  return NULL;
}
