/* sprung — engine/io/trace.c: the CSV recorder. Columns are fixed when the trace is opened;
 * each row is written from the data's current (always consistent) evaluation. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact_priv.h"
#include "internal.h"
#include "mathx.h"
#include "sprung/file.h"
#include "sprung/mesh.h"

struct sprTrace {
  FILE* f;
  int ncol;
  char** names;
  int io_error;
  sprAtomicFile* out; // rows go to a temporary beside the file until spr_trace_close commits it
  int flags;
  int nlink; // links with link geoms: per-link ground force columns (link_grf_cols)
  int* link; // their body ids
};

static int add_col(sprTrace* t, int* cap, const char* fmt, const char* a, const char* b) {
  if (t->ncol == *cap) {
    int nc = *cap ? 2 * *cap : 64;
    char** nn = realloc(t->names, (size_t)nc * sizeof(char*));
    if (!nn) return -1;
    t->names = nn;
    *cap = nc;
  }
  char buf[256];
  snprintf(buf, sizeof buf, fmt, a ? a : "", b ? b : "");
  t->names[t->ncol] = spr__strdup(buf);
  if (!t->names[t->ncol]) return -1;
  t->ncol++;
  return 0;
}

static const char* const kActCols[] = {"tau",       "tau_gearbox", "tau_motor", "tau_elastic",
                                       "E_elastic", "P_motor",     "P_diss"};
static const char* const kTopCols[] = {"com_x",  "com_y",     "com_z",   "vcom_x", "vcom_y", "vcom_z",    "E_kin",
                                       "E_grav", "E_elastic", "E_total", "W_in",   "W_diss", "E_residual"};

// a name on a `#` line: the rest of the line, so only line breaks need replacing
static void put_name(FILE* f, const char* s) {
  for (; s && *s; s++) fputc(*s == '\n' || *s == '\r' ? '_' : *s, f);
  fputc('\n', f);
}

// The drawing shape of a body from its mass and inertia: the uniform box with the same
// principal moments (full edge a_i = sqrt(6 (I_j + I_k - I_i) / m)), shown as a capsule when it
// is long and round (limbs). Principal axes as a rotation in the body frame.
static void body_shape(const sprModel* m, int b, const char** kind, double dim[3], double quat[4]) {
  const double mass = m->body_mass[b];
  double l[3], V[9];
  m3_sym_eig(m->body_inertia + 9 * b, l, V);
  m3_to_quat(quat, V);
  quat_normalize(quat);
  for (int i = 0; i < 3; i++) {
    double s = mass > 0 ? 6 * (l[(i + 1) % 3] + l[(i + 2) % 3] - l[i]) / mass : 0;
    dim[i] = s > 0 ? sqrt(s) : 0;
  }
  double big = fmax(dim[0], fmax(dim[1], dim[2]));
  *kind = "box";
  if (!(mass > 0))
    *kind = "none";
  else if (!(big > 1e-4)) { // a point mass: a small sphere
    *kind = "sphere";
    dim[0] = dim[1] = dim[2] = 0.02;
  } else {
    int a = dim[0] == big ? 0 : dim[1] == big ? 1 : 2;
    double w1 = dim[(a + 1) % 3], w2 = dim[(a + 2) % 3];
    if (big > 2 * fmax(w1, w2) && fmax(w1, w2) < 1.6 * fmin(w1, w2) + 1e-9) {
      // a capsule along principal axis a: dim = (length, radius, 0) along the shape's x
      double r = 0.25 * (w1 + w2), len = big;
      if (a != 0) { // rotate the shape so that its x axis is principal axis a
        double Ra[9], qa[4], qo[4];
        if (a == 1) {
          double R1[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
          memcpy(Ra, R1, sizeof Ra);
        } else {
          double R2[9] = {0, 0, -1, 0, 1, 0, 1, 0, 0};
          memcpy(Ra, R2, sizeof Ra);
        }
        m3_to_quat(qa, Ra);
        quat_mul(qo, quat, qa);
        quat_normalize(qo);
        memcpy(quat, qo, sizeof qo);
      }
      *kind = "capsule";
      dim[0] = len;
      dim[1] = r;
      dim[2] = 0;
    }
  }
}

// Visual meshes go into the trace's `#` lines, so a large one is thinned first by vertex
// clustering: vertices are snapped to a grid over the mesh's bounding box and merged per cell,
// triangles that collapse are dropped; the grid is coarsened until at most kMeshTriangles remain.
enum { kMeshTriangles = 4000 };

static int cell_cmp(const void* a, const void* b) {
  const long long* x = a;
  const long long* y = b;
  return x[0] < y[0] ? -1 : x[0] > y[0];
}

// writes the (possibly thinned) mesh as `# mesh`, `# mv`, `# mt` lines; 0, or -1 out of memory
static int write_mesh(FILE* f, int body, const sprMesh* me, const double rgba[4]) {
  const int nv = me->nvert, nt = me->ntri;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < nv; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], me->vert[3 * i + k]);
      hi[k] = fmax(hi[k], me->vert[3 * i + k]);
    }
  int* map = malloc(sizeof(int) * (size_t)(nv ? nv : 1));
  long long* key = malloc(sizeof(long long) * 2 * (size_t)(nv ? nv : 1));
  double* vout = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
  int* tout = malloc(sizeof(int) * 3 * (size_t)(nt ? nt : 1));
  if (!map || !key || !vout || !tout) {
    free(map);
    free(key);
    free(vout);
    free(tout);
    return -1;
  }
  int nvo = nv, nto = 0;
  for (int cells = 1 << 12;; cells /= 2) {
    if (nt <= kMeshTriangles) { // as it is
      for (int i = 0; i < nv; i++) map[i] = i;
      memcpy(vout, me->vert, sizeof(double) * 3 * (size_t)nv);
      nvo = nv;
    } else {
      double h[3];
      for (int k = 0; k < 3; k++) h[k] = (hi[k] - lo[k]) / cells + 1e-12;
      for (int i = 0; i < nv; i++) {
        long long c[3];
        for (int k = 0; k < 3; k++) c[k] = (long long)floor((me->vert[3 * i + k] - lo[k]) / h[k]);
        key[2 * i] = (c[0] * (cells + 1LL) + c[1]) * (cells + 1LL) + c[2];
        key[2 * i + 1] = i;
      }
      qsort(key, (size_t)nv, 2 * sizeof(long long), cell_cmp);
      nvo = 0;
      for (int i = 0; i < nv;) { // one output vertex per cell: the mean of its vertices
        int j = i;
        double m[3] = {0, 0, 0};
        while (j < nv && key[2 * j] == key[2 * i]) {
          for (int k = 0; k < 3; k++) m[k] += me->vert[3 * key[2 * j + 1] + k];
          map[key[2 * j + 1]] = nvo;
          j++;
        }
        for (int k = 0; k < 3; k++) vout[3 * nvo + k] = m[k] / (j - i);
        nvo++;
        i = j;
      }
    }
    nto = 0;
    for (int t = 0; t < nt; t++) {
      int a = map[me->tri[3 * t]], b = map[me->tri[3 * t + 1]], c = map[me->tri[3 * t + 2]];
      if (a == b || b == c || a == c) continue;
      tout[3 * nto] = a;
      tout[3 * nto + 1] = b;
      tout[3 * nto + 2] = c;
      nto++;
    }
    if (nto <= kMeshTriangles || cells <= 2) break;
  }
  fprintf(f, "# mesh %d %d %d %.3g %.3g %.3g %.3g\n", body, nvo, nto, rgba[0], rgba[1], rgba[2], rgba[3]);
  for (int i = 0; i < nvo; i++)
    fprintf(f, "%s%.6g %.6g %.6g%s", i % 40 ? " " : "# mv ", vout[3 * i], vout[3 * i + 1], vout[3 * i + 2],
            i % 40 == 39 || i == nvo - 1 ? "\n" : "");
  for (int t = 0; t < nto; t++)
    fprintf(f, "%s%d %d %d%s", t % 60 ? " " : "# mt ", tout[3 * t], tout[3 * t + 1], tout[3 * t + 2],
            t % 60 == 59 || t == nto - 1 ? "\n" : "");
  free(map);
  free(key);
  free(vout);
  free(tout);
  return 0;
}

// the `#` lines of a pose trace: what a viewer needs to draw the run without the model file
static int write_geometry(FILE* f, const sprModel* m) {
  fprintf(f, "# sprung trace 1: body poses; the lines below describe the model (SI units)\n# model ");
  put_name(f, m->name);
  fprintf(f, "# ground %.9g %.9g %.9g %.9g\n", m->ground.normal[0], m->ground.normal[1], m->ground.normal[2],
          m->ground.height);
  // planar: the root moves in x-z only and every revolute joint turns about the world y axis
  int planar = m->root_type == SPR_ROOT_SLIDER || m->root_type == SPR_ROOT_PLANAR_XZ ||
               m->root_type == SPR_ROOT_PLANAR_XZ_PITCH || m->root_type == SPR_ROOT_FIXED;
  for (int j = 1; j < m->njoint && planar; j++) {
    if (m->jnt_type[j] == SPR_JOINT_FIXED) continue;
    // the axis in world at the reference pose: compose joint frame rotations up the tree
    double a[3], R[9];
    memcpy(a, m->jnt_axis + 3 * j, sizeof a);
    for (int b = j; b >= 0; b = m->body_parent[b]) {
      memcpy(R, m->jnt_rot + 9 * b, sizeof R);
      double o[3];
      m3_mulv(o, R, a);
      memcpy(a, o, sizeof a);
    }
    if (m->jnt_type[j] == SPR_JOINT_REVOLUTE ? fabs(fabs(a[1]) - 1) > 1e-6 : fabs(a[1]) > 1e-6) planar = 0;
  }
  fprintf(f, "# planar %d\n", planar);
  for (int b = 0; b < m->nbody; b++) {
    const char* kind;
    double dim[3], q[4];
    body_shape(m, b, &kind, dim, q);
    const double* c = m->body_com + 3 * b;
    fprintf(f, "# body %d %d %.6g %s %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g ", b, m->body_parent[b],
            m->body_mass[b], kind, dim[0], dim[1], dim[2], c[0], c[1], c[2], q[0], q[1], q[2], q[3]);
    put_name(f, m->body_name[b]);
  }
  for (int k = 0; k < m->nq; k++) {
    int j = m->q_joint[k];
    const char* kind = j == 0 ? "root" : m->jnt_type[j] == SPR_JOINT_PRISMATIC ? "prismatic" : "revolute";
    fprintf(f, "# coord %s ", kind);
    put_name(f, m->q_name[k]);
  }
  for (int c = 0; c < m->ncontact; c++) {
    const double* p = m->con_pos + 3 * c;
    fprintf(f, "# contact %d %.6g %.6g %.6g %.6g ", m->con_body[c], p[0], p[1], p[2], m->con_radius[c]);
    put_name(f, m->con_name[c]);
  }
  for (int i = 0; i < spr_model_visual_count(m); i++) {
    int body;
    sprMesh me;
    double rgba[4];
    if (spr_model_visual(m, i, &body, &me, rgba) == SPR_OK && me.ntri > 0 && write_mesh(f, body, &me, rgba)) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- per-link ground force
// Every body with link geoms (the URDF's <collision> shapes, spr_spec_add_geom) gets the ground
// reaction on it, spr_ground_reaction(m, d, body): grf_x:, grf_y:, grf_z:<link> after the totals,
// and with SPR_TRACE_POSES its centre of pressure cop_x:, cop_y:, cop_z:<link> at the end of the row
// (the link's origin while it carries no load).

static int link_grf_cols(sprTrace* t, int* cap, const sprModel* m) {
  const int ng = spr_model_geom_count(m);
  t->link = malloc(sizeof(int) * (size_t)(ng + 1));
  if (!t->link) return -1;
  for (int b = 0; b < m->nbody; b++)
    for (int k = 0; k < ng; k++)
      if (spr__geom_body(m, k) == b) {
        t->link[t->nlink++] = b;
        break;
      }
  static const char* const fc[3] = {"grf_x:%s", "grf_y:%s", "grf_z:%s"};
  int bad = 0;
  for (int i = 0; i < t->nlink; i++)
    for (int k = 0; k < 3; k++) bad |= add_col(t, cap, fc[k], m->body_name[t->link[i]], NULL);
  return bad;
}

static int link_cop_cols(sprTrace* t, int* cap, const sprModel* m) {
  static const char* const pc[3] = {"cop_x:%s", "cop_y:%s", "cop_z:%s"};
  int bad = 0;
  for (int i = 0; i < t->nlink; i++)
    for (int k = 0; k < 3; k++) bad |= add_col(t, cap, pc[k], m->body_name[t->link[i]], NULL);
  return bad;
}

static void put(sprTrace* t, double v, int* first);

static void put_link_grf(sprTrace* t, const sprModel* m, sprData* d, int* first, int cop) {
  for (int i = 0; i < t->nlink; i++) {
    double F[3], P[3];
    spr_ground_reaction(m, d, t->link[i], F, P);
    if (!cop)
      for (int k = 0; k < 3; k++) put(t, F[k], first);
    else
      for (int k = 0; k < 3; k++) put(t, isfinite(P[k]) ? P[k] : d->body_xpos[3 * t->link[i] + k], first);
  }
}

sprTrace* spr_trace_open(const sprModel* m, const char* path, char* err, size_t errsz) {
  return spr_trace_open_opt(m, path, 0, err, errsz);
}

sprTrace* spr_trace_open_opt(const sprModel* m, const char* path, int flags, char* err, size_t errsz) {
  if (!m || !path) {
    spr__err(err, errsz, "model or path is NULL");
    return NULL;
  }
  sprTrace* t = calloc(1, sizeof *t);
  if (t && strlen(path) > 4000) {
    spr__err(err, errsz, "cannot write '%.64s...': the path is too long", path);
    free(t);
    return NULL;
  }
  if (!t) {
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  if (flags & ~SPR_TRACE_POSES) {
    spr__err(err, errsz, "unknown trace flags 0x%x", (unsigned)flags);
    free(t);
    return NULL;
  }
  t->flags = flags;
  int cap = 0, bad = 0;
  bad |= add_col(t, &cap, "t", NULL, NULL);
  for (int k = 0; k < m->nq; k++) bad |= add_col(t, &cap, "q:%s", m->q_name[k], NULL);
  for (int k = 0; k < m->nv; k++) bad |= add_col(t, &cap, "qd:%s", m->dof_name[k], NULL);
  for (size_t k = 0; k < sizeof kTopCols / sizeof kTopCols[0]; k++) bad |= add_col(t, &cap, "%s", kTopCols[k], NULL);
  for (int a = 0; a < m->nact; a++) {
    for (size_t k = 0; k < sizeof kActCols / sizeof kActCols[0]; k++)
      bad |= add_col(t, &cap, "%s:%s", kActCols[k], m->act_name[a]);
    for (int k = 0; k < m->act_plugin[a]->nextra; k++)
      bad |= add_col(t, &cap, "%s:%s", m->act_plugin[a]->extra_names[k], m->act_name[a]);
  }
  for (int c = 0; c < m->ncontact; c++) {
    bad |= add_col(t, &cap, "fn:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "ft_x:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "depth:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "mode:%s", m->con_name[c], NULL);
  }
  if (m->ncontact || spr_model_geom_count(m)) {
    bad |= add_col(t, &cap, "grf_x", NULL, NULL);
    bad |= add_col(t, &cap, "grf_y", NULL, NULL);
    bad |= add_col(t, &cap, "grf_z", NULL, NULL);
  }
  bad |= link_grf_cols(t, &cap, m);
  if (flags & SPR_TRACE_POSES) {
    static const char* const pc[] = {"px:%s", "py:%s", "pz:%s", "qw:%s", "qx:%s", "qy:%s", "qz:%s"};
    static const char* const cc[] = {"cp_x:%s", "cp_y:%s", "cp_z:%s", "cf_x:%s", "cf_y:%s", "cf_z:%s"};
    for (int b = 0; b < m->nbody; b++)
      for (int k = 0; k < 7; k++) bad |= add_col(t, &cap, pc[k], m->body_name[b], NULL);
    for (int c = 0; c < m->ncontact; c++)
      for (int k = 0; k < 6; k++) bad |= add_col(t, &cap, cc[k], m->con_name[c], NULL);
    for (int k = 0; k < m->nv; k++) bad |= add_col(t, &cap, "qfrc:%s", m->dof_name[k], NULL);
    bad |= link_cop_cols(t, &cap, m);
  }
  if (bad) {
    spr__err(err, errsz, "out of memory");
    spr_trace_abort(t);
    return NULL;
  }
  for (int i = 0; i < t->ncol; i++)
    for (const char* q = t->names[i]; *q; q++)
      if ((unsigned char)*q < 0x20 || *q == 0x7f) {
        spr__err(err, errsz,
                 "column '%s': a name with a control character (newline, tab, ...) cannot head a CSV column",
                 t->names[i]);
        spr_trace_abort(t);
        return NULL;
      }
  // write beside the file under a temporary name: an existing file stays as it was until the
  // trace is complete, and a failed run leaves no partial one
  if (!(t->out = spr_atomic_open(path, err, errsz))) {
    spr_trace_abort(t);
    return NULL;
  }
  t->f = spr_atomic_stream(t->out);
  if ((flags & SPR_TRACE_POSES) && write_geometry(t->f, m)) {
    spr__err(err, errsz, "out of memory writing the meshes of '%s'", path);
    spr_trace_abort(t);
    return NULL;
  }
  // RFC 4180: a name holding a comma or a quote is quoted, its quotes doubled
  for (int i = 0; i < t->ncol; i++) {
    const char* nm = t->names[i];
    if (i) fputc(',', t->f);
    if (strpbrk(nm, ",\"")) {
      fputc('"', t->f);
      for (const char* q = nm; *q; q++) {
        if (*q == '"') fputc('"', t->f);
        fputc(*q, t->f);
      }
      fputc('"', t->f);
    } else {
      fputs(nm, t->f);
    }
  }
  fputc('\n', t->f);
  return t;
}

static void put(sprTrace* t, double v, int* first) {
  if (fprintf(t->f, *first ? "%.10g" : ",%.10g", v) < 0) t->io_error = 1;
  *first = 0;
}

sprStatus spr_trace_write(sprTrace* t, const sprModel* m, sprData* d) {
  if (!t || !m || !d || !t->f)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_trace_write: %s",
                     !t || !t->f ? "the trace is NULL or closed" : "model or data is NULL");
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  int first = 1;
  put(t, d->time, &first);
  for (int k = 0; k < m->nq; k++) put(t, d->q[k], &first);
  for (int k = 0; k < m->nv; k++) put(t, d->qd[k], &first);
  double com[3], vcom[3];
  spr_com(m, d, com, vcom);
  sprEnergy e;
  spr_energy(m, d, &e);
  double top[] = {com[0],    com[1],    com[2],  vcom[0],   vcom[1],      vcom[2],   e.kinetic,
                  e.gravity, e.elastic, e.total, e.work_in, e.dissipated, e.residual};
  for (size_t k = 0; k < sizeof top / sizeof top[0]; k++) put(t, top[k], &first);
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorTelemetry* q = &d->act[a];
    double v[] = {q->tau[0], q->tau_gearbox, q->tau_motor, q->tau_elastic, q->E_elastic, q->P_motor, q->P_dissipated};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) put(t, v[k], &first);
    for (int k = 0; k < m->act_plugin[a]->nextra; k++) put(t, q->extra[k], &first);
  }
  for (int c = 0; c < m->ncontact; c++) {
    put(t, d->con_fn[c], &first);
    put(t, d->con_force[3 * c], &first);
    put(t, d->con_depth[c], &first);
    put(t, d->con_mode[c], &first);
  }
  if (m->ncontact || spr_model_geom_count(m)) {
    double F[3];
    spr_ground_reaction(m, d, SPR_NONE, F, NULL);
    for (int k = 0; k < 3; k++) put(t, F[k], &first);
  }
  put_link_grf(t, m, d, &first, 0);
  if (t->flags & SPR_TRACE_POSES) {
    for (int b = 0; b < m->nbody; b++) {
      double q[4];
      m3_to_quat(q, d->body_xrot + 9 * b);
      quat_normalize(q);
      for (int k = 0; k < 3; k++) put(t, d->body_xpos[3 * b + k], &first);
      for (int k = 0; k < 4; k++) put(t, q[k], &first);
    }
    for (int c = 0; c < m->ncontact; c++) {
      for (int k = 0; k < 3; k++) put(t, d->con_point[3 * c + k], &first);
      for (int k = 0; k < 3; k++) put(t, d->con_force[3 * c + k], &first);
    }
    for (int k = 0; k < m->nv; k++) put(t, d->qfrc_actuator[k] + d->qfrc_prescribed[k] + d->qfrc_applied[k], &first);
    put_link_grf(t, m, d, &first, 1);
  }
  if (fputc('\n', t->f) == EOF) t->io_error = 1;
  return t->io_error ? SPR_ERR_IO : SPR_OK;
}

static void trace_free(sprTrace* t) {
  for (int i = 0; i < t->ncol; i++) free(t->names[i]);
  free(t->names);
  free(t->link);
  free(t);
}

sprStatus spr_trace_close(sprTrace* t) {
  if (!t) return SPR_OK;
  sprStatus st = SPR_OK;
  if (t->out) {
    if (t->io_error)
      spr_atomic_abort(t->out); // a row went missing: keep the file as it was
    else
      st = spr_atomic_commit(t->out, NULL, 0);
  }
  int bad = t->io_error || st != SPR_OK;
  trace_free(t);
  return bad ? SPR_ERR_IO : SPR_OK;
}

void spr_trace_abort(sprTrace* t) {
  if (!t) return;
  spr_atomic_abort(t->out);
  trace_free(t);
}

int spr_trace_ncolumns(const sprTrace* t) { return t ? t->ncol : 0; }

const char* spr_trace_column(const sprTrace* t, int i) { return t && i >= 0 && i < t->ncol ? t->names[i] : NULL; }
