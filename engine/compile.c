/* sprung — engine/compile.c: spec -> immutable model. Checks the tree (one root, no cycles,
 * every parent present), orders bodies parents-first, lays out coordinates, resolves actuator
 * parameters and picks the time step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"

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
    spr__arena_free(&m->priv->arena);
    free(m->priv);
  }
  free(m);
}

static int root_nq(sprRootType t) {
  switch (t) {
    case SPR_ROOT_FIXED: return 0;
    case SPR_ROOT_SLIDER: return 1;
    case SPR_ROOT_PLANAR_XZ: return 2;
    case SPR_ROOT_PLANAR_XZ_PITCH: return 3;
    case SPR_ROOT_FLOATING: return 7;
  }
  return 0;
}

static int root_nv(sprRootType t) { return t == SPR_ROOT_FLOATING ? 6 : root_nq(t); }

sprModel* spr_compile(const sprSpec* s, char* err, size_t errsz) {
  if (!s) {
    spr__err(err, errsz, "spec is NULL");
    return NULL;
  }
  if (s->nbody < 1) {
    spr__err(err, errsz, "model has no bodies");
    return NULL;
  }
  int nb = s->nbody;
  int* parent_joint = malloc((size_t)nb * sizeof(int)); // spec joint whose child is body b
  int* order = malloc((size_t)nb * sizeof(int));        // model index -> spec body
  int* newidx = malloc((size_t)nb * sizeof(int));       // spec body -> model index
  int* stack = malloc((size_t)nb * sizeof(int));
  sprModel* m = calloc(1, sizeof *m);
  struct sprModelPriv* priv = calloc(1, sizeof *priv);
  if (!parent_joint || !order || !newidx || !stack || !m || !priv) {
    free(parent_joint); free(order); free(newidx); free(stack); free(m); free(priv);
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  m->priv = priv;
  priv->backend = &spr__bullet_backend;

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
  for (int b = 0; b < nb; b++) {
    int steps = 0, c = b;
    while (parent_joint[c] >= 0 && steps <= nb) {
      c = s->joint[parent_joint[c]].parent;
      steps++;
    }
    if (steps > nb || c != root) {
      spr__err(err, errsz, "joint '%s' is on a cycle: a model must be a tree", s->joint[parent_joint[b]].name);
      goto fail;
    }
  }

  // ---- depth-first order, children in joint order, so each subtree is contiguous
  {
    int n = 0, top = 0;
    stack[top++] = root;
    while (top > 0) {
      int b = stack[--top];
      order[n] = b;
      newidx[b] = n++;
      // push children in reverse joint order so the first joint's child comes first
      for (int j = s->njoint - 1; j >= 0; j--)
        if (s->joint[j].parent == b) stack[top++] = s->joint[j].child;
    }
  }

  // ---- sizes and coordinate layout
  m->nbody = m->njoint = nb;
  m->root_type = s->root.type;
  m->opt = s->opt;
  m->name = intern(&priv->arena, s->name ? s->name : "model");
  if (!m->name) goto nomem;

  char** body_name; int* body_parent; double *body_mass, *body_com, *body_inertia;
  ALLOC(body_name, nb); ALLOC(body_parent, nb); ALLOC(body_mass, nb); ALLOC(body_com, 3 * nb); ALLOC(body_inertia, 9 * nb);
  char** jnt_name; int *jnt_type, *jnt_qadr, *jnt_dadr, *jnt_nq, *jnt_nv, *jnt_limited;
  double *jnt_pos, *jnt_rot, *jnt_axis, *jnt_range, *jnt_limit_k, *jnt_limit_c, *jnt_stiffness, *jnt_rest, *jnt_damping;
  ALLOC(jnt_name, nb); ALLOC(jnt_type, nb); ALLOC(jnt_qadr, nb); ALLOC(jnt_dadr, nb); ALLOC(jnt_nq, nb);
  ALLOC(jnt_nv, nb); ALLOC(jnt_limited, nb); ALLOC(jnt_pos, 3 * nb); ALLOC(jnt_rot, 9 * nb); ALLOC(jnt_axis, 3 * nb);
  ALLOC(jnt_range, 2 * nb); ALLOC(jnt_limit_k, nb); ALLOC(jnt_limit_c, nb); ALLOC(jnt_stiffness, nb);
  ALLOC(jnt_rest, nb); ALLOC(jnt_damping, nb);

  int nq = 0, nv = 0;
  double total_mass = 0;
  for (int i = 0; i < nb; i++) {
    const sprBodyDef* bd = &s->body[order[i]];
    body_name[i] = (char*)intern(&priv->arena, bd->name);
    if (!body_name[i]) goto nomem;
    body_mass[i] = bd->mass;
    total_mass += bd->mass;
    v3_copy(body_com + 3 * i, bd->com);
    const double* I = bd->inertia;
    double Ib[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
    memcpy(body_inertia + 9 * i, Ib, sizeof Ib);
    if (i == 0) {
      body_parent[0] = -1;
      jnt_name[0] = (char*)intern(&priv->arena, s->root.name);
      if (!jnt_name[0]) goto nomem;
      jnt_type[0] = SPR_JOINT_FIXED;
      jnt_nq[0] = root_nq(s->root.type);
      jnt_nv[0] = root_nv(s->root.type);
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
      jnt_name[i] = (char*)intern(&priv->arena, jd->name);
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
    jnt_qadr[i] = nq;
    jnt_dadr[i] = nv;
    nq += jnt_nq[i];
    nv += jnt_nv[i];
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
        spr__err(err, errsz, "root body '%s' has no mass but its root joint lets it move: give it a mass, "
                 "or make a body with mass the root", body_name[0]);
        goto fail;
      }
      if (i > 0 && jnt_type[i] != SPR_JOINT_FIXED && !(sub[i] > 0)) {
        spr__err(err, errsz, "body '%s' has no mass and nothing attached below it has: joint '%s' moves no inertia "
                 "(give the body a mass, or make the joint fixed)", body_name[i], jnt_name[i]);
        goto fail;
      }
    }
    if (!(total_mass > 0)) {
      spr__err(err, errsz, "no body has mass");
      goto fail;
    }
  }

  // ---- initial state, names and per-coordinate maps
  double *q0, *qd0, *dof_armature; int *q_joint, *dof_joint; char **q_name, **dof_name;
  ALLOC(q0, nq); ALLOC(qd0, nv); ALLOC(dof_armature, nv); ALLOC(q_joint, nq); ALLOC(dof_joint, nv);
  ALLOC(q_name, nq); ALLOC(dof_name, nv);
  for (int i = 0; i < nb; i++) {
    for (int k = 0; k < jnt_nq[i]; k++) q_joint[jnt_qadr[i] + k] = i;
    for (int k = 0; k < jnt_nv[i]; k++) dof_joint[jnt_dadr[i] + k] = i;
    if (i > 0 && jnt_nq[i] == 1) {
      const sprJointDef* jd = &s->joint[parent_joint[order[i]]];
      q0[jnt_qadr[i]] = jd->q0;
      qd0[jnt_dadr[i]] = jd->qd0;
      dof_armature[jnt_dadr[i]] = jd->armature;
      q_name[jnt_qadr[i]] = (char*)jnt_name[i];
      dof_name[jnt_dadr[i]] = (char*)jnt_name[i];
    }
  }
  {
    static const char* const qsuf[5][7] = {
        {0}, {""}, {"_x", "_z"}, {"_x", "_z", "_pitch"}, {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}};
    static const char* const vsuf[5][6] = {
        {0}, {""}, {"_x", "_z"}, {"_x", "_z", "_pitch"}, {"_vx", "_vy", "_vz", "_wx", "_wy", "_wz"}};
    char buf[256];
    for (int k = 0; k < jnt_nq[0]; k++) {
      snprintf(buf, sizeof buf, "%s%s", jnt_name[0], qsuf[s->root.type][k]);
      if (!(q_name[k] = (char*)intern(&priv->arena, buf))) goto nomem;
      q0[k] = s->root.q0[k];
    }
    for (int k = 0; k < jnt_nv[0]; k++) {
      snprintf(buf, sizeof buf, "%s%s", jnt_name[0], vsuf[s->root.type][k]);
      if (!(dof_name[k] = (char*)intern(&priv->arena, buf))) goto nomem;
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
  int nc = s->ncontact;
  m->ncontact = nc;
  char** con_name; int* con_body; double *con_pos, *con_radius; sprContactParams* con_params;
  ALLOC(con_name, nc); ALLOC(con_body, nc); ALLOC(con_pos, 3 * nc); ALLOC(con_radius, nc); ALLOC(con_params, nc);
  for (int c = 0; c < nc; c++) {
    const sprContactDef* cd = &s->contact[c];
    if (!(con_name[c] = (char*)intern(&priv->arena, cd->name))) goto nomem;
    con_body[c] = newidx[cd->body];
    v3_copy(con_pos + 3 * c, cd->pos);
    con_radius[c] = cd->radius;
    con_params[c] = cd->params;
  }
  m->ground = s->ground;

  // ---- actuators: resolve parameters, check them, lay out internal states, add armature
  int na = s->nact, nparam = 0, nx = 0, ns = 0;
  for (int a = 0; a < na; a++) nparam += s->act[a].plugin->nparam;
  m->nact = na;
  char** act_name; const sprActuatorPlugin** act_plugin; int *act_njoint, *act_joint, *act_paramadr, *act_xadr, *act_sadr;
  double* act_param;
  ALLOC(act_name, na); ALLOC(act_plugin, na); ALLOC(act_njoint, na); ALLOC(act_joint, SPR_ACT_MAXJOINT * na);
  ALLOC(act_paramadr, na); ALLOC(act_xadr, na); ALLOC(act_sadr, na); ALLOC(act_param, nparam);
  ALLOC(priv->act_jinfo, SPR_ACT_MAXJOINT * na); ALLOC(priv->act_table, na); ALLOC(priv->act_ntable, na);
  ALLOC(priv->act_ref, na); ALLOC(priv->act_ref_user, na);
  nparam = 0;
  for (int a = 0; a < na; a++) {
    const sprSpecActuator* sa = &s->act[a];
    const sprActuatorPlugin* p = sa->plugin;
    if (!(act_name[a] = (char*)intern(&priv->arena, sa->name))) goto nomem;
    act_plugin[a] = p;
    act_njoint[a] = sa->njoint;
    act_paramadr[a] = nparam;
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
    for (int k = 0; k < p->nparam; k++) {
      if (isnan(sa->param[k])) {
        spr__err(err, errsz, "actuator '%s': required parameter '%s' (%s) is not set", sa->name, p->params[k].name,
                 p->params[k].doc);
        goto fail;
      }
      act_param[nparam + k] = sa->param[k];
    }
    char msg[256] = "";
    if (p->validate && p->validate(act_param + nparam, sa->njoint, &priv->act_jinfo[SPR_ACT_MAXJOINT * a], msg, sizeof msg)) {
      spr__err(err, errsz, "actuator '%s' (%s): %s", sa->name, p->name, msg);
      goto fail;
    }
    if (p->armature) {
      double arm[SPR_ACT_MAXJOINT] = {0};
      p->armature(act_param + nparam, sa->njoint, &priv->act_jinfo[SPR_ACT_MAXJOINT * a], arm);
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
    nparam += p->nparam;
  }
  m->nx = nx;
  m->ns = ns;

  // ---- armature DOFs (corrected exactly in the step, see step.c)
  priv->narm = 0;
  for (int k = 0; k < nv; k++)
    if (dof_armature[k] > 0) priv->narm++;
  ALLOC(priv->arm_dof, priv->narm);
  for (int k = 0, n = 0; k < nv; k++)
    if (dof_armature[k] > 0) priv->arm_dof[n++] = k;

  // ---- prescribed joints
  priv->npresc = 0;
  for (int j = 0; j < s->njoint; j++)
    if (s->presc_fn[j]) priv->npresc++;
  if (priv->npresc > SPR__MAX_PRESCRIBED) {
    spr__err(err, errsz, "at most %d joints may be prescribed (%d are)", SPR__MAX_PRESCRIBED, priv->npresc);
    goto fail;
  }
  ALLOC(priv->presc_dof, priv->npresc);
  ALLOC(priv->presc_fn, priv->npresc);
  ALLOC(priv->presc_user, priv->npresc);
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
  m->body_name = (const char* const*)body_name; m->body_parent = body_parent; m->body_mass = body_mass;
  m->body_com = body_com; m->body_inertia = body_inertia;
  m->jnt_name = (const char* const*)jnt_name; m->jnt_type = jnt_type; m->jnt_qadr = jnt_qadr; m->jnt_dadr = jnt_dadr;
  m->jnt_nq = jnt_nq; m->jnt_nv = jnt_nv; m->jnt_pos = jnt_pos; m->jnt_rot = jnt_rot; m->jnt_axis = jnt_axis;
  m->jnt_limited = jnt_limited; m->jnt_range = jnt_range; m->jnt_limit_k = jnt_limit_k; m->jnt_limit_c = jnt_limit_c;
  m->jnt_stiffness = jnt_stiffness; m->jnt_rest = jnt_rest; m->jnt_damping = jnt_damping;
  m->q0 = q0; m->qd0 = qd0; m->q_joint = q_joint; m->dof_joint = dof_joint; m->dof_armature = dof_armature;
  m->q_name = (const char* const*)q_name; m->dof_name = (const char* const*)dof_name;
  m->con_name = (const char* const*)con_name; m->con_body = con_body; m->con_pos = con_pos;
  m->con_radius = con_radius; m->con_params = con_params;
  m->act_name = (const char* const*)act_name; m->act_plugin = act_plugin; m->act_njoint = act_njoint;
  m->act_joint = act_joint; m->act_paramadr = act_paramadr; m->act_param = act_param; m->act_xadr = act_xadr;
  m->act_sadr = act_sadr;

  // ---- meshes and joint couplings (engine/geom.c)
  if (spr__compile_geom(s, m, newidx, err, errsz)) goto fail;

  // ---- automatic limit gains: a 50 Hz, critically damped one-sided spring on the joint's inertia
  {
    double* Md = calloc((size_t)nv + 1, sizeof(double));
    double* e = calloc((size_t)nv + 1, sizeof(double));
    double* zero = calloc((size_t)nv + 1, sizeof(double));
    double* col = calloc((size_t)nv + 1, sizeof(double));
    double* work = malloc(spr__rnea_work_size(m) * sizeof(double));
    int ok = Md && e && zero && col && work;
    for (int j = 0; ok && j < nv; j++) {
      e[j] = 1.0;
      spr__rnea(m, q0, zero, e, 0, col, work);
      e[j] = 0.0;
      Md[j] = col[j] + dof_armature[j];
    }
    for (int i = 1; ok && i < nb; i++) {
      if (!jnt_limited[i] || jnt_limit_k[i] > 0) continue;
      const double w = 2 * M_PI * 50.0, I = Md[jnt_dadr[i]];
      jnt_limit_k[i] = I * w * w;
      if (jnt_limit_c[i] == 0) jnt_limit_c[i] = 2.0 * I * w;
    }
    free(Md); free(e); free(zero); free(col); free(work);
    if (!ok) goto nomem;
  }

  // ---- time step
  m->timestep_suggested = spr_suggest_timestep(m, priv->timestep_reason, sizeof priv->timestep_reason);
  if (m->opt.timestep <= 0) m->opt.timestep = m->timestep_suggested;

  free(parent_joint); free(order); free(newidx); free(stack);
  return m;

nomem:
  spr__err(err, errsz, "out of memory");
fail:
  free(parent_joint); free(order); free(newidx); free(stack);
  spr_model_free(m);
  return NULL;
}
