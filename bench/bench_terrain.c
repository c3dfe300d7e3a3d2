/* sprung bench — bench_terrain.c: contact cost per step on terrain, sprung beside MuJoCo.
 *
 * A 1 kg block resting on four spheres (radius 1 cm, at the corners of a 0.2 x 0.1 m rectangle),
 * semi-implicit Euler at 1e-4 s, after 0.2 s of settling, on:
 *   plane   sprung's fast special case (closed form, no ODE) | MuJoCo's plane
 *   plane*  the same plane as an ODE terrain element (the geometry path; sprung only)
 *   mesh    a 1 m x 1 m triangle mesh, an N x N grid (2 N^2 triangles): ODE collides with the
 *           triangles of the open sheet; MuJoCo with the convex hull of the same vertices and one
 *           point 0.1 m below (MuJoCo meshes are convex: the hull is the solid under the sheet)
 *   hfield  the same N x N grid as a height field (ODE's | MuJoCo's hfield)
 * The contact cost per step is the step time minus that of the same block with its contacts
 * switched off (sprung: no contact elements; MuJoCo: contype = conaffinity = 0). Reps are
 * interleaved; medians with min-max are printed (or one JSON line with --json).
 * usage: bench_terrain [--reps N] [--grid N] [--quick] [--json] */
#include <math.h>
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mjcf_export.h"
#include "sprung/sprung.h"

static int g_grid = 64;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char* what, const char* msg) {
  fprintf(stderr, "bench_terrain: %s: %s\n", what, msg);
  exit(1);
}

// the grid's vertices and triangles, in the xy square [-0.5, 0.5]^2; closed (MuJoCo's hull):
// the border fanned to a point below
static void grid_mesh(int n, int closed, double** v, int* nv, int** t, int* nt) {
  int nvtop = (n + 1) * (n + 1);
  *nv = nvtop + (closed ? 1 : 0);
  *nt = 2 * n * n + (closed ? 4 * n : 0);
  *v = malloc((size_t)3 * *nv * sizeof(double));
  *t = malloc((size_t)3 * *nt * sizeof(int));
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      double* p = *v + 3 * (i * (n + 1) + j);
      p[0] = -0.5 + (double)j / n;
      p[1] = -0.5 + (double)i / n;
      p[2] = 0;
    }
  int k = 0;
  int* T = *t;
#define TRI(a, b, c) (T[k++] = (a), T[k++] = (b), T[k++] = (c))
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      TRI(a, b, d);
      TRI(a, d, c);
    }
  if (!closed) return;
  double* apex = *v + 3 * nvtop;
  apex[0] = apex[1] = 0;
  apex[2] = -0.1;
  // the border, walked counter-clockwise seen from above, fanned to the apex below
  for (int j = 0; j < n; j++) TRI(j + 1, j, nvtop);                               // y = -0.5
  for (int i = 0; i < n; i++) TRI((i + 1) * (n + 1) + n, i * (n + 1) + n, nvtop); // x = +0.5
  for (int j = 0; j < n; j++) TRI(n * (n + 1) + j, n * (n + 1) + j + 1, nvtop);   // y = +0.5
  for (int i = 0; i < n; i++) TRI(i * (n + 1), (i + 1) * (n + 1), nvtop);         // x = -0.5
#undef TRI
}

enum { T_NONE, T_PLANE_FAST, T_PLANE_ODE, T_MESH, T_HFIELD, NT };
static const char* const kName[NT] = {"none", "plane", "plane*", "mesh", "hfield"};

static const double kCorner[4][2] = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};

static sprModel* sprung_model(int terrain) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "block";
  b.mass = 1;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.003;
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 0.01;
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  spr_spec_set_options(s, &o);
  sprContactParams p = spr_contact_params_default();
  p.k = 1e4;
  p.c = 100;
  p.friction = SPR_FRICTION_COULOMB;
  for (int i = 0; terrain != T_NONE && i < 4; i++) {
    sprContactDef c = spr_contact_def_default();
    c.body = 0;
    c.pos[0] = kCorner[i][0];
    c.pos[1] = kCorner[i][1];
    c.radius = 0.01;
    c.params = p;
    spr_spec_add_contact(s, &c);
  }
  sprGeomDef t = spr_geom_def_default();
  double* v = NULL;
  int* tri = NULL;
  double* h = NULL;
  int nv, nt, n = g_grid;
  if (terrain == T_PLANE_ODE) {
    t.shape = SPR_SHAPE_PLANE;
  } else if (terrain == T_MESH) {
    grid_mesh(n, 0, &v, &nv, &tri, &nt);
    t.shape = SPR_SHAPE_MESH;
    t.nvert = nv;
    t.vert = v;
    t.ntri = nt;
    t.tri = tri;
  } else if (terrain == T_HFIELD) {
    h = calloc((size_t)(n + 1) * (n + 1), sizeof(double));
    t.shape = SPR_SHAPE_HEIGHTFIELD;
    t.hf_nx = t.hf_ny = n + 1;
    t.hf_dx = t.hf_dy = 1.0 / n;
    t.hf_height = h;
  }
  if (terrain >= T_PLANE_ODE) {
    if (spr_spec_add_terrain(s, &t) == SPR_NONE) die("terrain", spr_spec_error(s));
    spr_spec_set_ground_plane(s, 0);
  }
  free(v);
  free(tri);
  free(h);
  char err[512];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) die("compile", err);
  return m;
}

static char* mujoco_xml(int terrain) {
  size_t cap = 1 << 22, len = 0;
  char* x = malloc(cap);
#define P(...) (len += (size_t)snprintf(x + len, cap - len, __VA_ARGS__))
  P("<mujoco><option timestep='1e-4' integrator='Euler'/><asset>");
  int n = g_grid;
  if (terrain == T_MESH) {
    double* v;
    int *t, nv, nt;
    grid_mesh(n, 1, &v, &nv, &t, &nt);
    P("<mesh name='ground' vertex='");
    for (int i = 0; i < 3 * nv; i++) P("%.9g ", v[i]);
    P("' face='");
    for (int i = 0; i < 3 * nt; i++) P("%d ", t[i]);
    P("'/>");
    free(v);
    free(t);
  }
  if (terrain == T_HFIELD) P("<hfield name='ground' nrow='%d' ncol='%d' size='0.5 0.5 0.01 0.1'/>", n + 1, n + 1);
  P("</asset><worldbody>");
  if (terrain == T_PLANE_FAST) P("<geom type='plane' size='5 5 0.1'/>");
  if (terrain == T_MESH) P("<geom type='mesh' mesh='ground'/>");
  if (terrain == T_HFIELD) P("<geom type='hfield' hfield='ground'/>");
  if (terrain == T_NONE) P("<geom type='plane' size='5 5 0.1' contype='0' conaffinity='0'/>");
  P("<body pos='0 0 0.01'><freejoint/><inertial pos='0 0 0' mass='1' diaginertia='0.003 0.003 0.003'/>");
  for (int i = 0; i < 4; i++)
    P("<geom type='sphere' size='0.01' pos='%g %g 0' %s/>", kCorner[i][0], kCorner[i][1],
      terrain == T_NONE ? "contype='0' conaffinity='0'" : "");
  P("</body></worldbody></mujoco>");
#undef P
  return x;
}

static mjModel* mujoco_model(int terrain) {
  char* xml = mujoco_xml(terrain);
  char err[1000];
  mjModel* mm = spr_mjcf_load(xml, err, sizeof err);
  free(xml);
  if (!mm) die("MuJoCo", err);
  return mm;
}

typedef struct {
  double med, lo, hi;
} Stat;

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

static Stat stat_of(double* v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  Stat s = {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v[0], v[n - 1]};
  return s;
}

int main(int argc, char** argv) {
  int reps = 7, quick = 0, json = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--grid") && i + 1 < argc)
      g_grid = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--quick"))
      quick = 1;
    else if (!strcmp(argv[i], "--json"))
      json = 1;
    else {
      fprintf(stderr, "usage: bench_terrain [--reps N] [--grid N] [--quick] [--json]\n");
      return 2;
    }
  }
  if (reps < 1 || reps > 100 || g_grid < 2 || g_grid > 1000) die("options", "reps in [1, 100], grid in [2, 1000]");
  const long nsteps = quick ? 2000 : 20000, settle = 2000;
  sprModel* sm[NT];
  sprData* sd[NT];
  mjModel* mm[NT];
  mjData* md[NT];
  char err[512];
  int ncon_s[NT], ncon_m[NT];
  double us_s[NT][100], us_m[NT][100];
  for (int t = 0; t < NT; t++) {
    sm[t] = sprung_model(t);
    if (!(sd[t] = spr_data_new(sm[t], err, sizeof err))) die("data", err);
    mm[t] = t == T_PLANE_ODE ? NULL : mujoco_model(t);
    md[t] = mm[t] ? mj_makeData(mm[t]) : NULL;
  }
  for (int r = 0; r < reps; r++)
    for (int t = 0; t < NT; t++) {
      spr_data_reset(sm[t], sd[t]);
      for (long k = 0; k < settle; k++) spr_step(sm[t], sd[t]);
      double t0 = now();
      for (long k = 0; k < nsteps; k++)
        if (spr_step(sm[t], sd[t]) != SPR_OK) die("step", sd[t]->error);
      us_s[t][r] = 1e6 * (now() - t0) / (double)nsteps;
      ncon_s[t] = spr_model_has_geometry(sm[t]) ? spr_geom_contact_count(sm[t], sd[t]) : 0;
      if (!spr_model_has_geometry(sm[t]))
        for (int c = 0; c < sm[t]->ncontact; c++) ncon_s[t] += sd[t]->con_depth[c] > 0;
      if (!mm[t]) continue;
      mj_resetData(mm[t], md[t]);
      for (long k = 0; k < settle; k++) mj_step(mm[t], md[t]);
      t0 = now();
      for (long k = 0; k < nsteps; k++) mj_step(mm[t], md[t]);
      us_m[t][r] = 1e6 * (now() - t0) / (double)nsteps;
      ncon_m[t] = md[t]->ncon;
    }
  Stat S[NT], M[NT];
  for (int t = 0; t < NT; t++) {
    S[t] = stat_of(us_s[t], reps);
    if (mm[t]) M[t] = stat_of(us_m[t], reps);
  }
  const int ntri = 2 * g_grid * g_grid;
  if (json) {
    printf("{\"section\":\"terrain\",\"grid\":%d,\"mesh_triangles\":%d,\"steps\":%ld,\"reps\":%d,\"rows\":[", g_grid,
           ntri, nsteps, reps);
    for (int t = 0; t < NT; t++) {
      printf(
          "%s{\"terrain\":\"%s\",\"contacts_sprung\":%d,\"us_per_step_sprung\":{\"median\":%.4f,\"min\":%.4f,\"max\":%."
          "4f},"
          "\"contact_us_sprung\":%.4f",
          t ? "," : "", kName[t], ncon_s[t], S[t].med, S[t].lo, S[t].hi, S[t].med - S[T_NONE].med);
      if (mm[t])
        printf(
            ",\"contacts_mujoco\":%d,\"us_per_step_mujoco\":{\"median\":%.4f,\"min\":%.4f,\"max\":%.4f},"
            "\"contact_us_mujoco\":%.4f",
            ncon_m[t], M[t].med, M[t].lo, M[t].hi, M[t].med - M[T_NONE].med);
      printf("}");
    }
    printf("]}\n");
  } else {
    printf(
        "Contact cost on terrain: a block on four 1 cm spheres, Euler, dt 1e-4 s; mesh and height field %d x %d "
        "(%d triangles); median (min-max) of %d reps, us\n",
        g_grid, g_grid, ntri, reps);
    printf("%-8s %-9s %-24s %-14s %-9s %-24s %s\n", "terrain", "contacts", "sprung us/step", "contact us", "contacts",
           "MuJoCo us/step", "contact us");
    for (int t = 0; t < NT; t++) {
      printf("%-8s %-9d %6.3f (%.3f-%.3f)     %-14.3f ", kName[t], ncon_s[t], S[t].med, S[t].lo, S[t].hi,
             S[t].med - S[T_NONE].med);
      if (mm[t])
        printf("%-9d %6.3f (%.3f-%.3f)     %.3f\n", ncon_m[t], M[t].med, M[t].lo, M[t].hi, M[t].med - M[T_NONE].med);
      else
        printf("%-9s %s\n", "-", "(sprung's ODE path only)");
    }
  }
  for (int t = 0; t < NT; t++) {
    spr_data_free(sd[t]);
    spr_model_free(sm[t]);
    if (md[t]) mj_deleteData(md[t]);
    if (mm[t]) mj_deleteModel(mm[t]);
  }
  return 0;
}
