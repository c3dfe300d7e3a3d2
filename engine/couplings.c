/* sprung — engine/couplings.c: what a spec carries besides the tree and the dynamics proper: body
 * meshes (for drawing and contact geometry) and joint couplings (URDF <mimic>), and their
 * copies in the compiled model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"
#include "sprung/mesh.h"

typedef struct {
  int body;
  sprMeshKind kind;
  double rgba[4];
  sprMesh mesh; // owned, in the body frame
} SpecMesh;

typedef struct {
  int follower, leader; // spec joint ids
  double mult, offset;
} Coupling;

struct sprSpecGeom {
  int nmesh, cap_mesh;
  SpecMesh* mesh;
  int ncouple, cap_couple;
  Coupling* couple;
};

typedef struct {
  int body;
  double rgba[4];
  sprMesh mesh; // in the model's arena
} ModelMesh;

struct sprModelGeom {
  int nvisual, ncollision;
  ModelMesh* visual;
  ModelMesh* collision;
};

void spr__spec_geom_free(struct sprSpecGeom* g) {
  if (!g) return;
  for (int i = 0; i < g->nmesh; i++) spr_mesh_free(&g->mesh[i].mesh);
  free(g->mesh);
  free(g->couple);
  free(g);
}

static struct sprSpecGeom* geom_of(sprSpec* s) {
  if (!s->geom) s->geom = calloc(1, sizeof *s->geom);
  return s->geom;
}

static int grow(void** p, int* cap, int n, size_t elem) {
  if (n < *cap) return 1;
  int c = *cap ? 2 * *cap : 8;
  void* q = realloc(*p, (size_t)c * elem);
  if (!q) return 0;
  *p = q;
  *cap = c;
  return 1;
}

int spr_spec_add_mesh(sprSpec* s, int body, sprMeshKind kind, const sprMesh* mesh, const double pos[3],
                      const double rpy[3], const double rgba[4]) {
  if (!s) return SPR_NONE;
  if (body < 0 || body >= s->nbody) {
    snprintf(s->error, sizeof s->error, "mesh: body %d does not exist", body);
    return SPR_NONE;
  }
  if (kind != SPR_MESH_VISUAL && kind != SPR_MESH_COLLISION) {
    snprintf(s->error, sizeof s->error, "mesh on body '%s': unknown kind %d", s->body[body].name, (int)kind);
    return SPR_NONE;
  }
  if (!mesh || mesh->nvert <= 0 || mesh->ntri <= 0 || !mesh->vert || !mesh->tri) {
    snprintf(s->error, sizeof s->error, "mesh on body '%s' has no triangles", s->body[body].name);
    return SPR_NONE;
  }
  for (int i = 0; i < 3 * mesh->ntri; i++)
    if (mesh->tri[i] < 0 || mesh->tri[i] >= mesh->nvert) {
      snprintf(s->error, sizeof s->error, "mesh on body '%s': triangle %d names vertex %d of %d", s->body[body].name,
               i / 3, mesh->tri[i], mesh->nvert);
      return SPR_NONE;
    }
  double R[9], p[3] = {0, 0, 0}, e[3] = {0, 0, 0};
  if (pos) v3_copy(p, pos);
  if (rpy) v3_copy(e, rpy);
  if (!v3_finite(p) || !v3_finite(e)) {
    snprintf(s->error, sizeof s->error, "mesh on body '%s': pose is not finite", s->body[body].name);
    return SPR_NONE;
  }
  for (int i = 0; i < 3 * mesh->nvert; i++)
    if (!isfinite(mesh->vert[i])) {
      snprintf(s->error, sizeof s->error, "mesh on body '%s': vertex %d is not finite", s->body[body].name, i / 3);
      return SPR_NONE;
    }
  struct sprSpecGeom* g = geom_of(s);
  if (!g || !grow((void**)&g->mesh, &g->cap_mesh, g->nmesh, sizeof *g->mesh)) {
    snprintf(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  SpecMesh* sm = &g->mesh[g->nmesh];
  memset(sm, 0, sizeof *sm);
  sm->mesh.vert = malloc((size_t)mesh->nvert * 3 * sizeof(double));
  sm->mesh.tri = malloc((size_t)mesh->ntri * 3 * sizeof(int));
  if (!sm->mesh.vert || !sm->mesh.tri) {
    spr_mesh_free(&sm->mesh);
    snprintf(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  sm->mesh.nvert = mesh->nvert;
  sm->mesh.ntri = mesh->ntri;
  m3_from_rpy(R, e);
  for (int i = 0; i < mesh->nvert; i++) {
    double x[3];
    m3_mulv(x, R, mesh->vert + 3 * i);
    v3_add(sm->mesh.vert + 3 * i, x, p);
  }
  memcpy(sm->mesh.tri, mesh->tri, (size_t)mesh->ntri * 3 * sizeof(int));
  sm->body = body;
  sm->kind = kind;
  const double grey[4] = {0.7, 0.7, 0.7, 1};
  for (int k = 0; k < 4; k++) sm->rgba[k] = rgba && isfinite(rgba[k]) ? fmin(1, fmax(0, rgba[k])) : grey[k];
  return g->nmesh++;
}

sprStatus spr_spec_add_coupling(sprSpec* s, int follower, int leader, double multiplier, double offset) {
  if (!s) return SPR_ERR_INVALID;
  if (follower < 0 || follower >= s->njoint || leader < 0 || leader >= s->njoint) {
    snprintf(s->error, sizeof s->error, "coupling: joint %d or %d does not exist", follower, leader);
    return SPR_ERR_INVALID;
  }
  const sprJointDef *f = &s->joint[follower], *l = &s->joint[leader];
  if (follower == leader || f->type == SPR_JOINT_FIXED || l->type == SPR_JOINT_FIXED) {
    snprintf(s->error, sizeof s->error, "coupling of joint '%s' to '%s': both must be distinct moving joints", f->name,
             l->name);
    return SPR_ERR_INVALID;
  }
  if (!isfinite(multiplier) || !isfinite(offset)) {
    snprintf(s->error, sizeof s->error, "coupling of joint '%s' to '%s': multiplier and offset must be finite", f->name,
             l->name);
    return SPR_ERR_INVALID;
  }
  struct sprSpecGeom* g = geom_of(s);
  if (!g) return SPR_ERR_NOMEM;
  for (int i = 0; i < g->ncouple; i++)
    if (g->couple[i].follower == follower) {
      snprintf(s->error, sizeof s->error, "joint '%s' already follows joint '%s'", f->name,
               s->joint[g->couple[i].leader].name);
      return SPR_ERR_INVALID;
    }
  // no cycles: walk up the leaders of the leader
  for (int j = leader, steps = 0; steps <= g->ncouple; steps++) {
    if (j == follower) {
      snprintf(s->error, sizeof s->error, "coupling of joint '%s' to '%s' closes a cycle of couplings", f->name,
               l->name);
      return SPR_ERR_INVALID;
    }
    int next = -1;
    for (int i = 0; i < g->ncouple; i++)
      if (g->couple[i].follower == j) next = g->couple[i].leader;
    if (next < 0) break;
    j = next;
  }
  if (!grow((void**)&g->couple, &g->cap_couple, g->ncouple, sizeof *g->couple)) return SPR_ERR_NOMEM;
  g->couple[g->ncouple++] = (Coupling){follower, leader, multiplier, offset};
  return SPR_OK;
}

int spr_spec_coupling_count(const sprSpec* s) { return s && s->geom ? s->geom->ncouple : 0; }
int spr_model_coupling_count(const sprModel* m) { return m && m->priv ? m->priv->ncouple : 0; }

// Follower elimination: each follower's velocity is gain x its ultimate leader's (a chain of
// couplings multiplies the gains), so qd = G qd_r with the reduced coordinates the DOFs that
// follow no one, in DOF order. G^T M G couples two reduced coordinates when any of their DOFs
// are related along the DOF tree; its elimination tree (symbolic LTDL from the last coordinate
// up: a row's parent is its deepest remaining neighbour, which inherits the rest as fill) lets
// the factorisation walk parents as step.c's does on M. A model above kMaxReduced DOFs keeps
// the constraint rows (the symbolic pass is O(nred^2) in memory). 0, or -1 out of memory.
enum { kMaxReduced = 2048 };

static int reduced_map(sprModel* m) {
  struct sprModelPriv* P = m->priv;
  const int nv = m->nv, ncp = P->ncouple;
  P->nred = 0;
  if (nv > kMaxReduced) return 0;
  int* lead = spr__arena_alloc(&P->arena, (size_t)nv * sizeof(int));
  P->red_of = spr__arena_alloc(&P->arena, (size_t)nv * sizeof(int));
  P->red_gain = spr__arena_alloc(&P->arena, (size_t)nv * sizeof(double));
  P->red_parent = spr__arena_alloc(&P->arena, (size_t)nv * sizeof(int));
  if (!lead || !P->red_of || !P->red_gain || !P->red_parent) return -1;
  for (int k = 0; k < nv; k++) lead[k] = -1;
  for (int c = 0; c < ncp; c++) lead[P->couple_dof[2 * c]] = c;
  int nred = 0;
  for (int k = 0; k < nv; k++)
    if (lead[k] < 0) P->red_of[k] = nred++;
  for (int k = 0; k < nv; k++) {
    double g = 1;
    int j = k;
    for (int steps = 0; lead[j] >= 0 && steps <= ncp; steps++) { // no cycles (spr_spec_add_coupling)
      g *= P->couple_coef[2 * lead[j]];
      j = P->couple_dof[2 * lead[j] + 1];
    }
    P->red_of[k] = P->red_of[j];
    P->red_gain[k] = g;
  }
  unsigned char* adj = calloc((size_t)nred * (size_t)nred, 1); // adj[a * nred + b], b < a
  if (!adj) return -1;
  const int* par = P->dof_parent;
  for (int k = 0; k < nv; k++)
    for (int j = par[k]; j >= 0; j = par[j]) {
      const int a = P->red_of[k], b = P->red_of[j];
      if (a != b) adj[(size_t)(a > b ? a : b) * nred + (a > b ? b : a)] = 1;
    }
  double flops = 0;
  for (int a = nred - 1; a >= 0; a--) {
    int pa = -1;
    for (int b = a - 1; b >= 0 && pa < 0; b--)
      if (adj[(size_t)a * nred + b]) pa = b;
    P->red_parent[a] = pa;
    for (int b = 0; pa >= 0 && b < pa; b++)
      if (adj[(size_t)a * nred + b]) adj[(size_t)pa * nred + b] = 1;
  }
  free(adj);
  for (int a = 0; a < nred; a++) {
    int dpt = 1;
    for (int b = P->red_parent[a]; b >= 0; b = P->red_parent[b]) dpt++;
    flops += 0.5 * dpt * dpt;
  }
  P->red_flops = flops;
  P->nred = nred;
  return 0;
}

int spr__compile_geom(const sprSpec* s, sprModel* m, const int* newidx, char* err, size_t errsz) {
  struct sprModelPriv* priv = m->priv;
  const struct sprSpecGeom* g = s->geom;
  struct sprModelGeom* mg = spr__arena_alloc(&priv->arena, sizeof *mg);
  if (!mg) goto nomem;
  priv->geom = mg;
  int nm = g ? g->nmesh : 0;
  for (int i = 0; i < nm; i++) {
    if (g->mesh[i].kind == SPR_MESH_VISUAL)
      mg->nvisual++;
    else
      mg->ncollision++;
  }
  mg->visual = spr__arena_alloc(&priv->arena, (size_t)(mg->nvisual + 1) * sizeof(ModelMesh));
  mg->collision = spr__arena_alloc(&priv->arena, (size_t)(mg->ncollision + 1) * sizeof(ModelMesh));
  if (!mg->visual || !mg->collision) goto nomem;
  int nv = 0, nc = 0;
  for (int i = 0; i < nm; i++) {
    const SpecMesh* sm = &g->mesh[i];
    ModelMesh* mm = sm->kind == SPR_MESH_VISUAL ? &mg->visual[nv++] : &mg->collision[nc++];
    mm->body = newidx[sm->body];
    memcpy(mm->rgba, sm->rgba, sizeof mm->rgba);
    mm->mesh.nvert = sm->mesh.nvert;
    mm->mesh.ntri = sm->mesh.ntri;
    mm->mesh.vert = spr__arena_alloc(&priv->arena, (size_t)sm->mesh.nvert * 3 * sizeof(double));
    mm->mesh.tri = spr__arena_alloc(&priv->arena, (size_t)sm->mesh.ntri * 3 * sizeof(int));
    if (!mm->mesh.vert || !mm->mesh.tri) goto nomem;
    memcpy(mm->mesh.vert, sm->mesh.vert, (size_t)sm->mesh.nvert * 3 * sizeof(double));
    memcpy(mm->mesh.tri, sm->mesh.tri, (size_t)sm->mesh.ntri * 3 * sizeof(int));
  }
  // couplings: model DOFs; the follower starts on the constraint
  int ncp = g ? g->ncouple : 0;
  priv->ncouple = ncp;
  priv->couple_dof = spr__arena_alloc(&priv->arena, (size_t)(2 * ncp + 1) * sizeof(int));
  priv->couple_coef = spr__arena_alloc(&priv->arena, (size_t)(2 * ncp + 1) * sizeof(double));
  if (!priv->couple_dof || !priv->couple_coef) goto nomem;
  if (ncp > 0 && priv->npresc > 0) {
    spr__err(err, errsz,
             "joint '%s' follows joint '%s' (a coupling): couplings cannot be combined with prescribed joints",
             s->joint[g->couple[0].follower].name, s->joint[g->couple[0].leader].name);
    return -1;
  }
  double* q0 = (double*)m->q0;
  double* qd0 = (double*)m->qd0;
  // leaders first, so a chain of couplings starts consistent
  for (int pass = 0; pass <= ncp; pass++)
    for (int i = 0; i < ncp; i++) {
      const Coupling* c = &g->couple[i];
      int fj = newidx[s->joint[c->follower].child], lj = newidx[s->joint[c->leader].child];
      int fd = m->jnt_dadr[fj], ld = m->jnt_dadr[lj];
      priv->couple_dof[2 * i] = fd;
      priv->couple_dof[2 * i + 1] = ld;
      priv->couple_coef[2 * i] = c->mult;
      priv->couple_coef[2 * i + 1] = c->offset;
      q0[m->jnt_qadr[fj]] = c->mult * q0[m->jnt_qadr[lj]] + c->offset;
      qd0[fd] = c->mult * qd0[ld];
    }
  // each coupling's DOF path: the union of its two DOFs' ancestors along the DOF tree, deepest
  // first (DOF parents precede their children), for the factored solve (engine/constraints.c)
  const int* par = priv->dof_parent;
  int npath = 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int c = 0; c < ncp; c++) {
      if (pass) priv->couple_padr[c] = npath;
      int i = priv->couple_dof[2 * c], j = priv->couple_dof[2 * c + 1];
      while (i >= 0 || j >= 0) {
        const int k = i > j ? i : j;
        if (pass) priv->couple_path[npath] = k;
        npath++;
        if (i == k) i = par[k];
        if (j == k) j = par[k];
      }
    }
    if (pass) {
      priv->couple_padr[ncp] = npath;
      break;
    }
    priv->couple_padr = spr__arena_alloc(&priv->arena, (size_t)(ncp + 1) * sizeof(int));
    priv->couple_path = spr__arena_alloc(&priv->arena, (size_t)(npath + 1) * sizeof(int));
    if (!priv->couple_padr || !priv->couple_path) goto nomem;
    npath = 0;
  }
  if (ncp > 0 && reduced_map(m)) goto nomem;
  return 0;
nomem:
  spr__err(err, errsz, "out of memory");
  return -1;
}

// ---------------------------------------------------------------- model queries

static const struct sprModelGeom* mgeom(const sprModel* m) { return m && m->priv ? m->priv->geom : NULL; }

int spr_model_visual_count(const sprModel* m) { return mgeom(m) ? mgeom(m)->nvisual : 0; }
int spr_model_collision_count(const sprModel* m) { return mgeom(m) ? mgeom(m)->ncollision : 0; }

sprStatus spr_model_visual(const sprModel* m, int i, int* body, sprMesh* mesh, double rgba[4]) {
  const struct sprModelGeom* g = mgeom(m);
  if (!g || i < 0 || i >= g->nvisual) return SPR_ERR_INVALID;
  if (body) *body = g->visual[i].body;
  if (mesh) *mesh = g->visual[i].mesh;
  if (rgba) memcpy(rgba, g->visual[i].rgba, 4 * sizeof(double));
  return SPR_OK;
}

sprStatus spr_model_collision(const sprModel* m, int i, int* body, sprMesh* mesh) {
  const struct sprModelGeom* g = mgeom(m);
  if (!g || i < 0 || i >= g->ncollision) return SPR_ERR_INVALID;
  if (body) *body = g->collision[i].body;
  if (mesh) *mesh = g->collision[i].mesh;
  return SPR_OK;
}
