/* sprung — contact/collision.c: contact geometry of any shape (include/sprung/geom.h).
 *
 * ODE's collision library finds the contacts; sprung's laws (spr__contact_law, the same function
 * the plane fast path calls) compute the forces. Per evaluation:
 *   1. place every robot geom from its body's pose (terrain geoms never move);
 *   2. collide: dSpaceCollide on a hash space; the callback runs dCollide for robot-terrain pairs
 *      and for the self-collision pairs asked for, writing into the preallocated buffer; then
 *      what coplanar mesh triangles report becomes the plane's contacts (merge_coplanar) and
 *      duplicates of one touch are merged;
 *   3. match each contact to the last step's (same pair, nearest within match_distance) so
 *      stick-slip anchors persist, and turn it into forces on the body (and on the other body for
 *      self-collision), booking stored energy and dissipation in the ledger;
 *   4. at the step's end (update_modes) the contacts become the persistent set; a sticking contact
 *      that found no successor has lifted off and its stiction energy is booked as dissipated.
 * ODE objects live in the data (they hold poses), so one model serves any number of data in any
 * number of threads. ODE is initialised once per process (pthread_once). */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "collision_priv.h"
#include "mathx.h"
#include "ode_shim.h"

enum { QUAD_D_GROUND = 4, COUNT_SCRATCH = 512 };

// ---------------------------------------------------------------- ODE, once per process

static pthread_once_t g_ode_once = PTHREAD_ONCE_INIT;
static int g_ode_ok = 0, g_ode_mt = 0;
static pthread_mutex_t g_trimesh_lock = PTHREAD_MUTEX_INITIALIZER;
static _Thread_local int g_ode_thread_ready = 0;

static void ode_init_once(void) {
  g_ode_ok = spr__ode_init() == 0;
  // Without thread-local storage (Debian's build), ODE's trimesh colliders share one global
  // cache: collisions involving meshes are then serialised by g_trimesh_lock.
  g_ode_mt = dCheckConfiguration("ODE_EXT_mt_collisions");
  if (g_ode_ok) g_ode_ok = spr__ode_thread_init() == 0;
  if (g_ode_ok) g_ode_thread_ready = 1;
}

static int ode_ready(void) {
  pthread_once(&g_ode_once, ode_init_once);
  if (!g_ode_ok) return 0;
  // thread-local collider caches: each thread allocates its own once; global ones: nothing to do
  if (!g_ode_thread_ready) g_ode_thread_ready = g_ode_mt ? spr__ode_thread_init() == 0 : 1;
  return g_ode_thread_ready;
}

// ---------------------------------------------------------------- definitions

sprGeomDef spr_geom_def_default(void) {
  sprGeomDef g;
  memset(&g, 0, sizeof g);
  g.body = SPR_NONE;
  g.shape = SPR_SHAPE_SPHERE;
  g.normal[2] = 1.0;
  g.scale[0] = g.scale[1] = g.scale[2] = 1.0;
  g.params = spr_contact_params_default();
  return g;
}

sprGeomOptions spr_geom_options_default(void) {
  sprGeomOptions o;
  o.capacity = 0;
  o.match_distance = 0.01;
  o.point_reach = 0.05;
  return o;
}

static const char* shape_name(sprShape s) {
  static const char* const n[] = {"sphere", "box", "capsule", "cylinder", "mesh", "plane", "heightfield"};
  return (int)s >= 0 && (int)s < 7 ? n[s] : "unknown";
}

static struct sprGeomSpec* gspec(sprSpec* s) {
  if (!s->cgeom) {
    s->cgeom = calloc(1, sizeof *s->cgeom);
    if (s->cgeom) s->cgeom->opt = spr_geom_options_default();
  }
  return s->cgeom;
}

static void def_free(sprGeomDef* g) {
  free((char*)g->name);
  free((char*)g->file);
  free((double*)g->vert);
  free((int*)g->tri);
  free((double*)g->hf_height);
}

void spr__geom_spec_free(struct sprGeomSpec* g) {
  if (!g) return;
  for (int i = 0; i < g->ngeom; i++) def_free(&g->geom[i]);
  for (int i = 0; i < g->nterr; i++) def_free(&g->terr[i]);
  for (int i = 0; i < g->ncoll; i++) def_free(&g->coll[i]);
  free(g->geom);
  free(g->terr);
  free(g->coll);
  free(g->pair);
  free(g);
}

static void* dup_mem(const void* p, size_t n) {
  if (!p || n == 0) return NULL;
  void* q = malloc(n);
  if (q) memcpy(q, p, n);
  return q;
}

static int grow_defs(sprGeomDef** a, int* cap, int n) {
  if (n < *cap) return 0;
  int c = *cap ? 2 * *cap : 8;
  sprGeomDef* p = realloc(*a, (size_t)c * sizeof *p);
  if (!p) return -1;
  *a = p;
  *cap = c;
  return 0;
}

// A length read from a file or a definition within the limits (collision_priv.h): finite and in
// [lo, SPR__LEN_MAX]; else the message names the parameter (its terrain-file key) and the limit.
static int len_ok(const char* what, const char* key, double v, double lo, char* err, size_t errsz) {
  if (isfinite(v) && v >= lo && v <= SPR__LEN_MAX) return 1;
  if (isfinite(v) && v > SPR__LEN_MAX)
    spr__err(err, errsz, "%s: parameter %s: %g m is beyond the limit of %g m", what, key, v, SPR__LEN_MAX);
  else if (lo > 0 && isfinite(v) && v > 0)
    spr__err(err, errsz, "%s: parameter %s: %g m is below the limit of %g m", what, key, v, lo);
  else
    spr__err(err, errsz, "%s: parameter %s: %g m must be positive and finite", what, key, v);
  return 0;
}

// check the shape's sizes and read its data (mesh file, height-field CSV) into an owned copy
static int def_own(sprSpec* s, const sprGeomDef* in, sprGeomDef* out, const char* what, int terrain, char* err,
                   size_t errsz) {
  *out = *in;
  out->name = NULL;
  out->file = NULL;
  out->vert = NULL;
  out->tri = NULL;
  out->hf_height = NULL;
  const double* sz = in->size;
  for (int k = 0; k < 3; k++)
    if (!isfinite(in->pos[k]) || !isfinite(in->rpy[k])) {
      spr__err(err, errsz, "%s: position and orientation must be finite", what);
      return -1;
    }
  for (int k = 0; k < 3; k++)
    if (fabs(in->pos[k]) > SPR__LEN_MAX) {
      spr__err(err, errsz, "%s: parameter xyz: %g m is beyond the limit of %g m from the origin", what, in->pos[k],
               SPR__LEN_MAX);
      return -1;
    }
  // terrain sizes have a floor too (a link's <collision> shapes from published URDFs may be tiny)
  const double lo = terrain ? SPR__LEN_MIN : 0;
  switch (in->shape) {
    case SPR_SHAPE_SPHERE:
      if (!(sz[0] > 0) || !isfinite(sz[0])) {
        spr__err(err, errsz, "%s: sphere radius must be positive (got %g m)", what, sz[0]);
        return -1;
      }
      if (!len_ok(what, "radius", sz[0], lo, err, errsz)) return -1;
      break;
    case SPR_SHAPE_BOX:
      if (!(sz[0] > 0 && sz[1] > 0 && sz[2] > 0) || !v3_finite(sz)) {
        spr__err(err, errsz, "%s: box sizes must be positive (got %g %g %g m)", what, sz[0], sz[1], sz[2]);
        return -1;
      }
      for (int k = 0; k < 3; k++)
        if (!len_ok(what, "size", sz[k], lo, err, errsz)) return -1;
      break;
    case SPR_SHAPE_CAPSULE:
    case SPR_SHAPE_CYLINDER:
      if (!(sz[0] > 0 && sz[1] > 0) || !isfinite(sz[0]) || !isfinite(sz[1])) {
        spr__err(err, errsz, "%s: %s radius and length must be positive (got %g, %g m)", what, shape_name(in->shape),
                 sz[0], sz[1]);
        return -1;
      }
      if (!len_ok(what, "radius", sz[0], lo, err, errsz) || !len_ok(what, "length", sz[1], lo, err, errsz)) return -1;
      break;
    case SPR_SHAPE_PLANE: {
      if (!terrain) {
        spr__err(err, errsz, "%s: a plane can only be terrain", what);
        return -1;
      }
      double n = v3_norm(in->normal);
      if (!(n > 0) || !isfinite(n) || !isfinite(in->height)) {
        spr__err(err, errsz, "%s: plane normal must be finite and non-zero, height finite", what);
        return -1;
      }
      if (fabs(in->height) > SPR__LEN_MAX) {
        spr__err(err, errsz, "%s: parameter height: %g m is beyond the limit of %g m", what, in->height, SPR__LEN_MAX);
        return -1;
      }
      v3_scale(out->normal, in->normal, 1.0 / n);
      break;
    }
    case SPR_SHAPE_MESH: {
      if (!(in->scale[0] > 0 && in->scale[1] > 0 && in->scale[2] > 0) || !v3_finite(in->scale)) {
        spr__err(err, errsz, "%s: mesh scale must be positive (got %g %g %g)", what, in->scale[0], in->scale[1],
                 in->scale[2]);
        return -1;
      }
      int nv, nt;
      double* v = NULL;
      int* t = NULL;
      if (in->file) {
        if (spr__mesh_file(s, in->file, in->scale, &nv, &v, &nt, &t, err, errsz)) return -1;
      } else {
        if (in->nvert < 3 || in->ntri < 1 || !in->vert || !in->tri) {
          spr__err(err, errsz, "%s: a mesh needs a file or at least 3 vertices and 1 triangle", what);
          return -1;
        }
        nv = in->nvert;
        nt = in->ntri;
        v = malloc((size_t)3 * nv * sizeof(double));
        t = dup_mem(in->tri, (size_t)3 * nt * sizeof(int));
        if (!v || !t) {
          free(v);
          free(t);
          spr__err(err, errsz, "out of memory");
          return -1;
        }
        for (int i = 0; i < 3 * nv; i++) v[i] = in->vert[i] * in->scale[i % 3];
      }
      char label[600];
      const int say_file = in->file && !strstr(what, in->file);
      snprintf(label, sizeof label, "%s%s%s%s", what, say_file ? " (mesh '" : "", say_file ? in->file : "",
               say_file ? "')" : "");
      int far = -1;
      for (int i = 0; i < 3 * nv && far < 0; i++)
        if (fabs(v[i]) > SPR__LEN_MAX) far = i / 3; // (NaN: spr__mesh_check's message)
      if (far >= 0) {
        spr__err(err, errsz, "%s: vertex %d at (%g, %g, %g) m (after scale) is beyond the limit of %g m", label, far,
                 v[3 * far], v[3 * far + 1], v[3 * far + 2], SPR__LEN_MAX);
        free(v);
        free(t);
        return -1;
      }
      if (spr__mesh_check(label, nv, v, nt, t, err, errsz)) {
        free(v);
        free(t);
        return -1;
      }
      out->nvert = nv;
      out->ntri = nt;
      out->vert = v;
      out->tri = t;
      break;
    }
    case SPR_SHAPE_HEIGHTFIELD: {
      if (!terrain) {
        spr__err(err, errsz, "%s: a height field can only be terrain", what);
        return -1;
      }
      if (!(in->hf_dx > 0 && in->hf_dy > 0) || !isfinite(in->hf_dx) || !isfinite(in->hf_dy)) {
        spr__err(err, errsz, "%s: height-field spacing dx, dy must be positive (got %g, %g m)", what, in->hf_dx,
                 in->hf_dy);
        return -1;
      }
      if (!len_ok(what, "dx", in->hf_dx, SPR__HF_DX_MIN, err, errsz) ||
          !len_ok(what, "dy", in->hf_dy, SPR__HF_DX_MIN, err, errsz))
        return -1;
      double* h = NULL;
      int nx, ny;
      if (in->file) {
        if (spr__hfield_read_csv(in->file, &h, &nx, &ny, err, errsz)) return -1;
      } else {
        nx = in->hf_nx;
        ny = in->hf_ny;
        if (nx < 2 || ny < 2 || !in->hf_height) {
          spr__err(err, errsz, "%s: a height field needs a file or a grid of at least 2 x 2 heights", what);
          return -1;
        }
        double gb;
        const long limit = spr__hf_cell_limit(&gb);
        if ((long)nx * ny > limit) {
          spr__err(err, errsz,
                   "%s: %d x %d heights: more than the limit of %ld cells (the smaller of %ld and what half of this "
                   "machine's %.3g GB of memory holds)",
                   what, nx, ny, limit, (long)SPR__HF_CELLS_MAX, gb);
          return -1;
        }
        for (long i = 0; i < (long)nx * ny; i++)
          if (!isfinite(in->hf_height[i]) || fabs(in->hf_height[i]) > SPR__LEN_MAX) {
            spr__err(err, errsz, "%s: height at row %ld, column %ld is %g: %s", what, i / nx, i % nx, in->hf_height[i],
                     isfinite(in->hf_height[i]) ? "beyond the limit of 1e4 m" : "not a finite number (a hole)");
            return -1;
          }
        h = dup_mem(in->hf_height, (size_t)nx * ny * sizeof(double));
        if (!h) {
          spr__err(err, errsz, "out of memory");
          return -1;
        }
      }
      // the extent, not only the spacing: ODE's cell indices are ints of (coordinate / dx)
      if (!len_ok(what, "dx x (columns - 1)", (nx - 1) * in->hf_dx, 0, err, errsz) ||
          !len_ok(what, "dy x (rows - 1)", (ny - 1) * in->hf_dy, 0, err, errsz)) {
        free(h);
        return -1;
      }
      out->hf_nx = nx;
      out->hf_ny = ny;
      out->hf_height = h;
      break;
    }
    default: spr__err(err, errsz, "%s: unknown shape %d", what, (int)in->shape); return -1;
  }
  if ((in->name && !(out->name = spr__strdup(in->name))) || (in->file && !(out->file = spr__strdup(in->file)))) {
    def_free(out);
    spr__err(err, errsz, "out of memory");
    return -1;
  }
  return 0;
}

int spr_spec_add_geom(sprSpec* s, const sprGeomDef* def) {
  if (!s) return SPR_NONE;
  if (!def) {
    spr__err(s->error, sizeof s->error, "geom definition is NULL");
    return SPR_NONE;
  }
  struct sprGeomSpec* g = gspec(s);
  if (!g) {
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  char what[300];
  if (def->body < 0 || def->body >= s->nbody) {
    spr__err(s->error, sizeof s->error, "geom %s: body %d does not exist", def->name ? def->name : "", def->body);
    return SPR_NONE;
  }
  if (def->name)
    snprintf(what, sizeof what, "geom '%s'", def->name);
  else
    snprintf(what, sizeof what, "geom '%s:g%d' (%s)", s->body[def->body].name, g->ngeom, shape_name(def->shape));
  char msg[512];
  if (spr_contact_params_check(&def->params, msg, sizeof msg) != SPR_OK) {
    spr__err(s->error, sizeof s->error, "%s: %s", what, msg);
    return SPR_NONE;
  }
  if (grow_defs(&g->geom, &g->cap_geom, g->ngeom)) {
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  sprGeomDef o;
  if (def_own(s, def, &o, what, 0, s->error, sizeof s->error)) return SPR_NONE;
  if (o.file && spr_spec_add_file(s, o.file) != SPR_OK) {
    def_free(&o);
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  g->geom[g->ngeom] = o;
  return g->ngeom++;
}

int spr_spec_geom_count(const sprSpec* s) { return s && s->cgeom ? s->cgeom->ngeom : 0; }

sprGeomDef* spr_spec_geom(sprSpec* s, int geom) {
  if (!s || !s->cgeom || geom < 0 || geom >= s->cgeom->ngeom) return NULL;
  return &s->cgeom->geom[geom];
}

int spr_spec_add_terrain(sprSpec* s, const sprGeomDef* def) {
  if (!s) return SPR_NONE;
  if (!def) {
    spr__err(s->error, sizeof s->error, "terrain definition is NULL");
    return SPR_NONE;
  }
  struct sprGeomSpec* g = gspec(s);
  if (!g || grow_defs(&g->terr, &g->cap_terr, g->nterr)) {
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  char what[300];
  if (def->name)
    snprintf(what, sizeof what, "terrain '%s'", def->name);
  else if (def->file)
    snprintf(what, sizeof what, "terrain %d (%s '%s')", g->nterr, shape_name(def->shape), def->file);
  else
    snprintf(what, sizeof what, "terrain %d (%s)", g->nterr, shape_name(def->shape));
  sprGeomDef o;
  if (def_own(s, def, &o, what, 1, s->error, sizeof s->error)) return SPR_NONE;
  if (o.file && spr_spec_add_file(s, o.file) != SPR_OK) {
    def_free(&o);
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_NONE;
  }
  g->terr[g->nterr] = o;
  return g->nterr++;
}

int spr_spec_terrain_count(const sprSpec* s) { return s && s->cgeom ? s->cgeom->nterr : 0; }

sprStatus spr_spec_set_ground_plane(sprSpec* s, int on) {
  if (!s) return SPR_ERR_INVALID;
  struct sprGeomSpec* g = gspec(s);
  if (!g) return SPR_ERR_NOMEM;
  g->no_ground_plane = !on;
  return SPR_OK;
}

sprStatus spr_spec_add_collision_shape(sprSpec* s, const sprGeomDef* def) {
  if (!s || !def) return SPR_ERR_INVALID;
  struct sprGeomSpec* g = gspec(s);
  if (!g || grow_defs(&g->coll, &g->cap_coll, g->ncoll)) {
    spr__err(s->error, sizeof s->error, "out of memory");
    return SPR_ERR_NOMEM;
  }
  if (def->body < 0 || def->body >= s->nbody) {
    spr__err(s->error, sizeof s->error, "collision shape: body %d does not exist", def->body);
    return SPR_ERR_INVALID;
  }
  // kept as given: sizes are checked and meshes read when the shape is used
  sprGeomDef o = *def;
  o.name = NULL;
  o.vert = NULL;
  o.tri = NULL;
  o.hf_height = NULL;
  o.file = def->file ? spr__strdup(def->file) : NULL;
  if (def->file && !o.file) return SPR_ERR_NOMEM;
  if (def->vert || def->tri) {
    o.vert = dup_mem(def->vert, (size_t)3 * def->nvert * sizeof(double));
    o.tri = dup_mem(def->tri, (size_t)3 * def->ntri * sizeof(int));
  }
  g->coll[g->ncoll++] = o;
  return SPR_OK;
}

int spr_spec_use_collision(sprSpec* s, int body, const sprContactParams* params) {
  if (!s || !params) return -1;
  struct sprGeomSpec* g = gspec(s);
  if (!g) return -1;
  int made = 0;
  for (int i = 0; i < g->ncoll; i++) {
    if (body != SPR_NONE && g->coll[i].body != body) continue;
    sprGeomDef d = g->coll[i];
    d.params = *params;
    d.name = NULL;
    char nm[300];
    snprintf(nm, sizeof nm, "%s:collision%d", s->body[d.body].name, i);
    d.name = nm;
    if (spr_spec_add_geom(s, &d) == SPR_NONE) return -1;
    made++;
  }
  if (made == 0) {
    if (body == SPR_NONE)
      spr__err(s->error, sizeof s->error, "the model has no <collision> shapes");
    else
      spr__err(s->error, sizeof s->error, "link '%s' has no <collision> shape", s->body[body].name);
    return -1;
  }
  return made;
}

sprStatus spr_spec_self_collision(sprSpec* s, int a, int b) {
  if (!s) return SPR_ERR_INVALID;
  if (a < 0 || b < 0 || a >= s->nbody || b >= s->nbody || a == b) {
    spr__err(s->error, sizeof s->error, "self-collision: bodies %d and %d must be two different existing bodies", a, b);
    return SPR_ERR_INVALID;
  }
  struct sprGeomSpec* g = gspec(s);
  if (!g) return SPR_ERR_NOMEM;
  if (g->npair == g->cap_pair) {
    int c = g->cap_pair ? 2 * g->cap_pair : 8;
    int* p = realloc(g->pair, (size_t)2 * c * sizeof(int));
    if (!p) return SPR_ERR_NOMEM;
    g->pair = p;
    g->cap_pair = c;
  }
  g->pair[2 * g->npair] = a;
  g->pair[2 * g->npair + 1] = b;
  g->npair++;
  return SPR_OK;
}

sprStatus spr_spec_set_geom_options(sprSpec* s, const sprGeomOptions* o) {
  if (!s || !o) return SPR_ERR_INVALID;
  if (o->capacity < 0 || !(o->match_distance > 0) || !(o->point_reach > 0) || !isfinite(o->match_distance) ||
      !isfinite(o->point_reach)) {
    spr__err(s->error, sizeof s->error,
             "geom options: capacity must be >= 0 (got %d), match_distance and point_reach positive (got %g, %g m)",
             o->capacity, o->match_distance, o->point_reach);
    return SPR_ERR_INVALID;
  }
  struct sprGeomSpec* g = gspec(s);
  if (!g) return SPR_ERR_NOMEM;
  g->opt = *o;
  return SPR_OK;
}

sprGeomOptions spr_spec_geom_options(const sprSpec* s) {
  return s && s->cgeom ? s->cgeom->opt : spr_geom_options_default();
}

// ---------------------------------------------------------------- compile

void spr__geom_model_free(struct sprGeomModel* g) {
  if (!g) return;
  for (int i = 0; i < g->nitem; i++) {
    free(g->item[i].vert);
    free(g->item[i].tri);
    free((char*)g->item[i].name);
  }
  for (int i = 0; i < g->nterr; i++) {
    free(g->terr[i].vert);
    free(g->terr[i].tri);
    free(g->terr[i].hf);
    free(g->terr[i].tplane);
    free(g->terr[i].twv);
    free(g->terr[i].tflat);
    free(g->terr[i].tnbr);
    free((char*)g->terr[i].name);
  }
  free(g->item);
  free(g->terr);
  free(g->pair);
  free(g);
}

static char* fmt_name(const char* given, const char* fmt, const char* a, int i) {
  char buf[256];
  if (given)
    snprintf(buf, sizeof buf, "%s", given);
  else
    snprintf(buf, sizeof buf, fmt, a, i);
  return spr__strdup(buf);
}

static int copy_mesh(int nv, const double* v, int nt, const int* t, double** ov, int** ot) {
  *ov = dup_mem(v, (size_t)3 * nv * sizeof(double));
  *ot = dup_mem(t, (size_t)3 * nt * sizeof(int));
  return *ov && *ot ? 0 : -1;
}

// Two triangles are coplanar when their unit normals differ by at most this (|n1 x n2|, rad) and
// they point the same way (and, not sharing an edge, their planes' offsets differ by at most
// kCoplanar times the geom's size): exactly coplanar triangles in double precision differ by
// rounding (1e-16), single-precision mesh files by about 1e-7.
static const double kCoplanar = 1e-6;

static int normals_parallel(const double* a, const double* b) {
  double c[3];
  v3_cross(c, a, b);
  return v3_dot(a, b) > 0 && v3_dot(c, c) <= kCoplanar * kCoplanar;
}

static int edge_cmp(const void* x, const void* y) {
  const int* a = x;
  const int* b = y;
  return a[0] != b[0] ? (a[0] < b[0] ? -1 : 1) : a[1] != b[1] ? (a[1] < b[1] ? -1 : 1) : 0;
}

// a terrain mesh's triangles in the world: vertices, planes, and which edges are shared with a
// coplanar neighbour (the mesh check has made sure an edge has at most two triangles)
static int mesh_planes(Terrain* tr) {
  const int nt = tr->ntri;
  tr->tplane = malloc((size_t)4 * nt * sizeof(double));
  tr->twv = malloc((size_t)9 * nt * sizeof(double));
  tr->tflat = calloc((size_t)3 * nt, 1);
  tr->tnbr = malloc((size_t)3 * nt * sizeof(int));
  int* e = malloc((size_t)12 * nt * sizeof(int));
  if (!tr->tplane || !tr->twv || !tr->tflat || !tr->tnbr || !e) {
    free(e);
    return -1;
  }
  for (int i = 0; i < nt; i++) {
    double* w = tr->twv + 9 * i;
    for (int k = 0; k < 3; k++) {
      m3_mulv(w + 3 * k, tr->R, tr->vert + 3 * tr->tri[3 * i + k]);
      v3_add(w + 3 * k, w + 3 * k, tr->pos);
    }
    double u[3], v[3], n[3];
    v3_sub(u, w + 3, w);
    v3_sub(v, w + 6, w);
    v3_cross(n, u, v);
    v3_scale(n, n, 1.0 / v3_norm(n)); // the mesh check refused degenerate triangles
    v3_copy(tr->tplane + 4 * i, n);
    tr->tplane[4 * i + 3] = (v3_dot(n, w) + v3_dot(n, w + 3) + v3_dot(n, w + 6)) / 3;
    for (int k = 0; k < 3; k++) {
      int a = tr->tri[3 * i + k], b = tr->tri[3 * i + (k + 1) % 3];
      int* r = e + 4 * (3 * i + k);
      r[0] = a < b ? a : b;
      r[1] = a < b ? b : a;
      r[2] = i;
      r[3] = k;
    }
  }
  qsort(e, (size_t)3 * nt, 4 * sizeof(int), edge_cmp);
  for (int j = 0; j < 3 * nt; j++) tr->tnbr[j] = -1;
  for (int j = 0; j + 1 < 3 * nt; j++) {
    const int *a = e + 4 * j, *b = e + 4 * (j + 1);
    if (a[0] != b[0] || a[1] != b[1]) continue;
    tr->tnbr[3 * a[2] + a[3]] = b[2];
    tr->tnbr[3 * b[2] + b[3]] = a[2];
    if (normals_parallel(tr->tplane + 4 * a[2], tr->tplane + 4 * b[2]))
      tr->tflat[3 * a[2] + a[3]] = tr->tflat[3 * b[2] + b[3]] = 1;
  }
  free(e);
  return 0;
}

// the radius of a ball about the item's origin that holds it in any orientation, m
static double item_radius(const GeomItem* it, double point_reach) {
  const double* s = it->size;
  if (it->kind == GI_POINT_ELEMENT) return point_reach; // the ray
  switch (it->shape) {
    case SPR_SHAPE_SPHERE: return s[0];
    case SPR_SHAPE_BOX: return 0.5 * sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    case SPR_SHAPE_CAPSULE: return s[0] + 0.5 * s[1];
    case SPR_SHAPE_CYLINDER: return sqrt(s[0] * s[0] + 0.25 * s[1] * s[1]);
    default: break;
  }
  double r = 0;
  for (int k = 0; k < it->nvert; k++) r = fmax(r, v3_norm(it->vert + 3 * k));
  return r;
}

// samples of a height field that a ball of radius r can cover at once (its AABB's span in
// cells plus the cells either end of it), at most the whole grid
static double hf_zone(const Terrain* tr, double r) {
  return fmin(2 * r / tr->dx + 3, tr->nx) * fmin(2 * r / tr->dy + 3, tr->ny);
}

int spr__geom_compile(const sprSpec* s, sprModel* m, const int* newidx, char* err, size_t errsz) {
  const struct sprGeomSpec* gs = s->cgeom;
  // the plane fast path always has its plane: contact elements on no ground at all (`none`,
  // spr_spec_set_ground_plane(s, 0), no terrain) take the geometry path, which finds nothing
  if (!gs || (gs->ngeom == 0 && gs->nterr == 0 && !(gs->no_ground_plane && s->ncontact > 0))) return 0;
  if (!ode_ready()) {
    spr__err(err, errsz, "ODE's collision library failed to initialise");
    return -1;
  }
  struct sprGeomModel* g = calloc(1, sizeof *g);
  if (!g) goto nomem;
  m->priv->cgeom = g;
  g->opt = gs->opt;
  g->ngeom = gs->ngeom;
  g->nitem = gs->ngeom + s->ncontact;
  g->item = calloc((size_t)g->nitem + 1, sizeof *g->item);
  g->nterr = gs->nterr + (gs->no_ground_plane ? 0 : 1);
  g->terr = calloc((size_t)g->nterr + 1, sizeof *g->terr);
  g->npair = gs->npair;
  g->pair = calloc((size_t)2 * g->npair + 1, sizeof(int));
  if (!g->item || !g->terr || !g->pair) goto nomem;
  double gn = v3_norm(m->opt.gravity);
  if (gn > 0)
    v3_scale(g->up, m->opt.gravity, -1.0 / gn);
  else
    v3_set(g->up, 0, 0, 1);
  int per_item_cap = 0;
  for (int i = 0; i < gs->ngeom; i++) {
    const sprGeomDef* d = &gs->geom[i];
    GeomItem* it = &g->item[i];
    it->kind = GI_GEOM;
    it->index = i;
    it->body = newidx[d->body];
    it->shape = d->shape;
    v3_copy(it->pos, d->pos);
    m3_from_rpy(it->R, d->rpy);
    v3_copy(it->size, d->size);
    it->params = &d->params; // copied below into the model's own storage
    if (!(it->name = fmt_name(d->name, "%s:g%d", s->body[d->body].name, i))) goto nomem;
    if (d->shape == SPR_SHAPE_MESH) {
      it->nvert = d->nvert;
      it->ntri = d->ntri;
      if (copy_mesh(d->nvert, d->vert, d->ntri, d->tri, &it->vert, &it->tri)) goto nomem;
      if (d->nvert > per_item_cap) per_item_cap = d->nvert;
    }
  }
  for (int c = 0; c < s->ncontact; c++) {
    // (the model's con_* arrays are published later: read the spec's elements)
    const sprContactDef* cd = &s->contact[c];
    GeomItem* it = &g->item[gs->ngeom + c];
    it->kind = cd->radius > 0 ? GI_SPHERE_ELEMENT : GI_POINT_ELEMENT;
    it->index = c;
    it->body = newidx[cd->body];
    it->shape = SPR_SHAPE_SPHERE;
    v3_copy(it->pos, cd->pos);
    m3_identity(it->R);
    it->size[0] = cd->radius;
    if (!(it->name = spr__strdup(cd->name))) goto nomem;
  }
  int t = 0;
  if (!gs->no_ground_plane) {
    Terrain* tr = &g->terr[t++];
    tr->shape = SPR_SHAPE_PLANE;
    v3_copy(tr->normal, m->ground.normal);
    tr->height = m->ground.height;
    m3_identity(tr->R);
    if (!(tr->name = spr__strdup("ground"))) goto nomem;
  }
  for (int i = 0; i < gs->nterr; i++, t++) {
    const sprGeomDef* d = &gs->terr[i];
    Terrain* tr = &g->terr[t];
    tr->shape = d->shape;
    v3_copy(tr->pos, d->pos);
    m3_from_rpy(tr->R, d->rpy);
    v3_copy(tr->size, d->size);
    v3_copy(tr->normal, d->normal);
    tr->height = d->height;
    if (!(tr->name = fmt_name(d->name, "%sterrain%d", "", i))) goto nomem;
    if (d->shape == SPR_SHAPE_MESH) {
      tr->nvert = d->nvert;
      tr->ntri = d->ntri;
      if (copy_mesh(d->nvert, d->vert, d->ntri, d->tri, &tr->vert, &tr->tri) || mesh_planes(tr)) goto nomem;
      g->has_mesh = 1;
    } else if (d->shape == SPR_SHAPE_HEIGHTFIELD) {
      tr->nx = d->hf_nx;
      tr->ny = d->hf_ny;
      tr->dx = d->hf_dx;
      tr->dy = d->hf_dy;
      tr->hf = malloc((size_t)tr->nx * tr->ny * sizeof(double));
      if (!tr->hf) goto nomem;
      // ODE's rows run along its local z, which the placement turns into world -y: reverse them
      for (int r = 0; r < tr->ny; r++)
        memcpy(tr->hf + (size_t)(tr->ny - 1 - r) * tr->nx, d->hf_height + (size_t)r * tr->nx,
               (size_t)tr->nx * sizeof(double));
    }
  }
  for (int i = 0; i < gs->ngeom; i++)
    if (g->item[i].shape == SPR_SHAPE_MESH) g->has_mesh = 1;
  // ODE's height-field collider groups the triangles under a geom into planes with work and
  // memory growing as the square of the samples it covers (16 bytes x samples^2 of reserved
  // lists): a geom large for the grid is refused instead of stalling every step
  int big = -1;
  for (int i = 0; i < g->nitem; i++) {
    const double r = item_radius(&g->item[i], g->opt.point_reach);
    if (r > g->item_radius) g->item_radius = r, big = i;
  }
  for (int ti = 0; ti < g->nterr && big >= 0; ti++) {
    const Terrain* tr = &g->terr[ti];
    if (tr->shape != SPR_SHAPE_HEIGHTFIELD) continue;
    const double zone = hf_zone(tr, g->item_radius);
    if (zone > SPR__HF_ZONE_MAX) {
      spr__err(err, errsz,
               "terrain '%s': parameters dx=%g dy=%g m: geom '%s' (%.3g m across) covers up to %.0f of its samples at "
               "once, more than the %d ODE's height-field collider can handle per step: use a coarser grid (dx, dy of "
               "at least %.3g m) or a mesh",
               tr->name, tr->dx, tr->dy, g->item[big].name, 2 * g->item_radius, zone, SPR__HF_ZONE_MAX,
               2 * g->item_radius / (sqrt((double)SPR__HF_ZONE_MAX) - 3));
      return -1;
    }
  }
  for (int p = 0; p < 2 * g->npair; p++) g->pair[p] = newidx[gs->pair[p]];
  // the contact parameters of the link geoms, in the model's arena (the spec may go away)
  {
    sprContactParams* prm = spr__arena_alloc(&m->priv->arena, (size_t)(g->nitem + 1) * sizeof *prm);
    if (!prm) goto nomem;
    for (int i = 0; i < g->nitem; i++) {
      prm[i] = i < gs->ngeom ? gs->geom[i].params : s->contact[i - gs->ngeom].params;
      g->item[i].params = &prm[i];
    }
  }
  // automatic: 16 per item, and a mesh as many as it has vertices (each can touch), plus 64
  if (g->opt.capacity > 0) {
    g->capacity = g->opt.capacity;
  } else {
    long cap = 64;
    for (int i = 0; i < g->nitem; i++)
      cap += g->item[i].shape == SPR_SHAPE_MESH && g->item[i].nvert > 16 ? g->item[i].nvert : 16;
    g->capacity = cap > 10000000 ? 10000000 : (int)cap;
  }
  // a link mesh touching a plane makes up to one contact per vertex: refuse what cannot fit
  for (int i = 0; i < gs->ngeom; i++)
    if (g->item[i].shape == SPR_SHAPE_MESH && g->item[i].nvert > g->capacity) {
      spr__err(
          err, errsz,
          "geom '%s': its collision mesh%s%s%s has %d vertices, so it can make up to %d contacts, more than the "
          "contact "
          "buffer holds (capacity %d, short by %d): raise the capacity (sprGeomOptions.capacity, <sprung:collision "
          "capacity=...>) or simplify the mesh",
          g->item[i].name, gs->geom[i].file ? " '" : "", gs->geom[i].file ? gs->geom[i].file : "",
          gs->geom[i].file ? "'" : "", g->item[i].nvert, g->item[i].nvert, g->capacity, g->item[i].nvert - g->capacity);
      return -1;
    }
  (void)per_item_cap;
  return 0;
nomem:
  spr__err(err, errsz, "out of memory");
  return -1;
}

// ---------------------------------------------------------------- data

typedef struct GContact {
  int item, other; // other: terrain index >= 0, or -1 - item for self-collision
  double pos[3], normal[3], depth;
  double pbody[3]; // the contact point in the body frame (lift-off accounting)
  double anchor[3];
  double vt_last[3]; // slip velocity at the last mode update (the stick-slip law's reversal test)
  int mode;
  double force[3], fn;
} GContact;

struct sprGeomData {
  dSpaceID space;
  dGeomID* item_geom;      // (nitem)
  dGeomID* terr_geom;      // (nterr)
  dTriMeshDataID* tmd;     // (nitem + nterr), NULL where not a mesh
  dHeightfieldDataID* hfd; // (nterr)
  dContactGeom* raw;       // (capacity) ODE's output
  int* raw_item;           // (capacity) the item and other of each raw contact
  int* raw_other;
  dContactGeom* scratch; // (COUNT_SCRATCH) for counting what did not fit
  int nraw, overflow;
  GContact* cur;  // (capacity) this evaluation
  GContact* prev; // (capacity) the persistent set from the last step's end
  int ncur, nprev;
  unsigned char* used; // (capacity) matching
  GContact* show;      // the contacts of the last evaluation (cur, or prev after a step's end)
  int nshow;
  const struct sprGeomModel* gm;
  int nitem, nterr, capacity;
  int lock; // take g_trimesh_lock around the collision pass
  // merge_mesh_pair: a plane outside the space, the merged contacts, the groups' planes
  dGeomID plane;
  dContactGeom* out; // (capacity)
  int* out_item;     // (capacity)
  int* out_other;
  int* grp;          // (capacity) each raw contact's group, or -1
  int* grp_tri;      // (capacity) each group's first triangle
  int broken;        // an ODE call threw (out of memory): this data's ODE objects are not used again
  dGeomID* hf_probe; // (nitem) a copy of each robot geom, posed in a height field's frame (hf_touch)
};

static void set_pose(dGeomID g, const double* p, const double* R) {
  dMatrix3 M;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) M[4 * i + j] = R[3 * i + j];
    M[4 * i + 3] = 0;
  }
  dGeomSetPosition(g, p[0], p[1], p[2]);
  dGeomSetRotation(g, M);
}

static dGeomID make_shape(sprShape sh, const double* size) {
  switch (sh) {
    case SPR_SHAPE_SPHERE: return spr__ode_geom(SPR_ODE_SPHERE, size);
    case SPR_SHAPE_BOX: return spr__ode_geom(SPR_ODE_BOX, size);
    case SPR_SHAPE_CAPSULE: return spr__ode_geom(SPR_ODE_CAPSULE, size);
    case SPR_SHAPE_CYLINDER: return spr__ode_geom(SPR_ODE_CYLINDER, size);
    default: return NULL;
  }
}

enum { CAT_TERRAIN = 1, CAT_ROBOT = 2 };

// ODE's trimesh and height-field colliders grow working buffers (OPCODE's lists of touched
// triangles, the height field's cell buffers) on first use and keep them. Colliding each kind of
// shape once over the whole of a mesh makes them reach their largest size here, at data
// creation, instead of in the step loop. (A mesh-mesh pair can still grow its pair list the
// first time it overlaps more triangle pairs than before.) -1 where ODE threw.
static int warm_up(struct sprGeomData* g, dGeomID target) {
  dReal bb[6];
  dGeomGetAABB(target, bb);
  double c[3], e[3];
  for (int k = 0; k < 3; k++) {
    c[k] = 0.5 * (bb[2 * k] + bb[2 * k + 1]);
    e[k] = 0.5 * (bb[2 * k + 1] - bb[2 * k]) + 1e-3;
  }
  const double r = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  const double a[5][3] = {{2 * e[0], 2 * e[1], 2 * e[2]}, {r}, {r, r}, {r, 2 * r}, {2 * e[2]}};
  static const sprOdeKind kind[5] = {SPR_ODE_BOX, SPR_ODE_SPHERE, SPR_ODE_CAPSULE, SPR_ODE_CYLINDER, SPR_ODE_RAY};
  int rc = 0;
  for (int k = 0; k < 5 && rc == 0; k++) {
    dGeomID probe = spr__ode_geom(kind[k], a[k]);
    if (!probe) return -1;
    if (k == 4)
      dGeomRaySet(probe, c[0], c[1], c[2] + e[2], 0, 0, -1);
    else
      dGeomSetPosition(probe, c[0], c[1], c[2]);
    if (spr__ode_collide(probe, target, COUNT_SCRATCH, g->scratch, sizeof(dContactGeom)) < 0) rc = -1;
    dGeomDestroy(probe);
  }
  return rc;
}

// A height field's buffers grow with the samples a geom covers (ODE's zone), and its grouping of
// the zone's triangles into planes reserves, for the k-th plane, room for every triangle after
// the k-th: most when no two triangles are coplanar. So the probes, each within a ball of the
// largest robot item's radius and aligned with the grid, collide with a stand-in grid of the real
// spacing, as many samples as that ball can cover, with pseudo-random heights, set on the same
// geom; then the real heights go back. Probing the whole real grid instead costs time and memory
// growing as the square of its samples (a 300 x 300 grid: 15 s). -1 where ODE threw.
static int warm_up_hfield(struct sprGeomData* g, dGeomID geo, const Terrain* tr, const double* R, double radius,
                          dHeightfieldDataID real) {
  const double r = radius + fmax(tr->dx, tr->dy);
  const int nx = (int)fmin(ceil(2 * r / tr->dx) + 4, tr->nx), ny = (int)fmin(ceil(2 * r / tr->dy) + 4, tr->ny);
  const double amp = fmin(tr->dx, tr->dy);
  double* h = malloc((size_t)nx * ny * sizeof(double));
  if (!h) return -1;
  uint64_t x = 0x9e3779b97f4a7c15u;
  for (long k = 0; k < (long)nx * ny; k++) {
    x = x * 6364136223846793005u + 1442695040888963407u;
    h[k] = amp * (double)(x >> 11) * 0x1p-53;
  }
  dHeightfieldDataID stand = spr__ode_hfield_data(h, (nx - 1) * tr->dx, (ny - 1) * tr->dy, nx, ny, 0, amp);
  if (!stand) {
    free(h);
    return -1;
  }
  dGeomHeightfieldSetHeightfieldData(geo, stand);
  set_pose(geo, tr->pos, R);               // its AABB from the stand-in's bounds
  const double up[3] = {R[1], R[4], R[7]}; // the grid's height axis (local y) in the world
  double c[3];
  v3_copy(c, tr->pos);
  v3_addscl(c, up, 0.5 * amp);
  const double a[5][3] = {
      {2 * radius, 2 * radius, 2 * radius}, {radius}, {0.5 * radius, radius}, {0.5 * radius, radius}, {2 * radius}};
  static const sprOdeKind kind[5] = {SPR_ODE_BOX, SPR_ODE_SPHERE, SPR_ODE_CAPSULE, SPR_ODE_CYLINDER, SPR_ODE_RAY};
  int rc = 0;
  for (int k = 0; k < 5 && rc == 0; k++) {
    dGeomID probe = spr__ode_geom(kind[k], a[k]);
    if (!probe) {
      rc = -1;
      break;
    }
    if (k == 4)
      dGeomRaySet(probe, c[0] + radius * up[0], c[1] + radius * up[1], c[2] + radius * up[2], -up[0], -up[1], -up[2]);
    else
      set_pose(probe, c, R);
    if (spr__ode_collide(probe, geo, COUNT_SCRATCH, g->scratch, sizeof(dContactGeom)) < 0) rc = -1;
    dGeomDestroy(probe);
  }
  dGeomHeightfieldSetHeightfieldData(geo, real);
  set_pose(geo, tr->pos, R);
  if (rc == 0) dGeomHeightfieldDataDestroy(stand); // (after an exception ODE's state is unknown: leave it)
  free(h);
  return rc;
}

struct sprGeomData* spr__geom_data_new(const sprModel* m, char* err, size_t errsz) {
  const struct sprGeomModel* gm = m->priv->cgeom;
  if (!ode_ready()) {
    spr__err(err, errsz, "ODE's collision library failed to initialise");
    return NULL;
  }
  struct sprGeomData* g = calloc(1, sizeof *g);
  if (!g) goto nomem;
  const int cap = gm->capacity;
  g->nitem = gm->nitem;
  g->nterr = gm->nterr;
  g->capacity = cap;
  g->lock = gm->has_mesh && !g_ode_mt;
  g->gm = gm;
  g->item_geom = calloc((size_t)gm->nitem + 1, sizeof(dGeomID));
  g->terr_geom = calloc((size_t)gm->nterr + 1, sizeof(dGeomID));
  g->tmd = calloc((size_t)(gm->nitem + gm->nterr) + 1, sizeof(dTriMeshDataID));
  g->hfd = calloc((size_t)gm->nterr + 1, sizeof(dHeightfieldDataID));
  g->raw = calloc((size_t)cap, sizeof(dContactGeom));
  g->raw_item = calloc((size_t)cap, sizeof(int));
  g->raw_other = calloc((size_t)cap, sizeof(int));
  g->scratch = calloc(COUNT_SCRATCH, sizeof(dContactGeom));
  g->cur = calloc((size_t)cap, sizeof(GContact));
  g->prev = calloc((size_t)cap, sizeof(GContact));
  g->used = calloc((size_t)cap, 1);
  g->out = calloc((size_t)cap, sizeof(dContactGeom));
  g->out_item = calloc((size_t)cap, sizeof(int));
  g->out_other = calloc((size_t)cap, sizeof(int));
  g->grp = calloc((size_t)cap, sizeof(int));
  g->grp_tri = calloc((size_t)cap, sizeof(int));
  g->plane = spr__ode_geom(SPR_ODE_PLANE, (const double[4]){0, 0, 1, 0});
  if (!g->item_geom || !g->terr_geom || !g->tmd || !g->hfd || !g->raw || !g->raw_item || !g->raw_other || !g->scratch ||
      !g->cur || !g->prev || !g->used || !g->out || !g->out_item || !g->out_other || !g->grp || !g->grp_tri ||
      !g->plane)
    goto nomem;
  // a simple space: AABB tests over all pairs (a robot has tens of geoms); ODE's hash space
  // allocates its hash table on every call, which the step loop must not do
  g->space = spr__ode_simple_space();
  if (!g->space) goto nomem;
  dSpaceSetCleanup(g->space, 0); // sprung destroys its geoms itself
  // self-collision pairs: which bodies' geoms must see each other
  for (int i = 0; i < gm->nitem; i++) {
    const GeomItem* it = &gm->item[i];
    dGeomID geo;
    if (it->kind == GI_POINT_ELEMENT)
      geo = spr__ode_geom(SPR_ODE_RAY, &gm->opt.point_reach);
    else if (it->shape == SPR_SHAPE_MESH)
      geo = spr__ode_trimesh(&g->tmd[i], it->nvert, it->vert, it->ntri, it->tri);
    else
      geo = make_shape(it->shape, it->size);
    if (!geo) goto nomem;
    g->item_geom[i] = geo;
    if (it->kind == GI_POINT_ELEMENT) {
      dGeomRaySetClosestHit(geo, 1);
      dGeomRaySetBackfaceCull(geo, 1);
    }
    unsigned long coll = CAT_TERRAIN;
    for (int p = 0; p < 2 * gm->npair; p++)
      if (gm->pair[p] == it->body) coll |= CAT_ROBOT;
    dGeomSetCategoryBits(geo, CAT_ROBOT);
    dGeomSetCollideBits(geo, coll);
    dGeomSetData(geo, (void*)(intptr_t)(i + 1));
    dSpaceAdd(g->space, geo);
  }
  int has_hf = 0;
  for (int t = 0; t < gm->nterr; t++) has_hf |= gm->terr[t].shape == SPR_SHAPE_HEIGHTFIELD;
  if (has_hf) {
    if (!(g->hf_probe = calloc((size_t)gm->nitem + 1, sizeof(dGeomID)))) goto nomem;
    for (int i = 0; i < gm->nitem; i++) {
      const GeomItem* it = &gm->item[i];
      if (it->kind == GI_POINT_ELEMENT)
        g->hf_probe[i] = spr__ode_geom(SPR_ODE_RAY, &gm->opt.point_reach);
      else if (it->shape == SPR_SHAPE_MESH)
        g->hf_probe[i] = spr__ode_trimesh_geom(g->tmd[i]);
      else
        g->hf_probe[i] = make_shape(it->shape, it->size);
      if (!g->hf_probe[i]) goto nomem;
    }
  }
  static const double hf_rot[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0}; // ODE's height axis (local y) up
  for (int t = 0; t < gm->nterr; t++) {
    const Terrain* tr = &gm->terr[t];
    dGeomID geo = NULL;
    double R[9];
    switch (tr->shape) {
      case SPR_SHAPE_PLANE: {
        const double a[4] = {tr->normal[0], tr->normal[1], tr->normal[2], tr->height};
        geo = spr__ode_geom(SPR_ODE_PLANE, a);
        break;
      }
      case SPR_SHAPE_MESH:
        geo = spr__ode_trimesh(&g->tmd[gm->nitem + t], tr->nvert, tr->vert, tr->ntri, tr->tri);
        if (geo) set_pose(geo, tr->pos, tr->R);
        break;
      case SPR_SHAPE_HEIGHTFIELD: {
        double lo = tr->hf[0], hi = tr->hf[0];
        for (long k = 1; k < (long)tr->nx * tr->ny; k++) {
          lo = fmin(lo, tr->hf[k]);
          hi = fmax(hi, tr->hf[k]);
        }
        g->hfd[t] = spr__ode_hfield_data(tr->hf, (tr->nx - 1) * tr->dx, (tr->ny - 1) * tr->dy, tr->nx, tr->ny, lo, hi);
        if (!g->hfd[t]) goto nomem;
        geo = spr__ode_hfield(g->hfd[t]);
        m3_mul(R, tr->R, hf_rot);
        if (geo) set_pose(geo, tr->pos, R);
        break;
      }
      default:
        geo = make_shape(tr->shape, tr->size);
        if (geo) set_pose(geo, tr->pos, tr->R);
        break;
    }
    if (!geo) goto nomem;
    g->terr_geom[t] = geo;
    dGeomSetCategoryBits(geo, CAT_TERRAIN);
    dGeomSetCollideBits(geo, CAT_ROBOT);
    dGeomSetData(geo, (void*)(intptr_t)(-(t + 1)));
    dSpaceAdd(g->space, geo);
  }
  if (g->lock) pthread_mutex_lock(&g_trimesh_lock);
  int warm = 0;
  for (int i = 0; i < gm->nitem && warm == 0; i++)
    if (gm->item[i].shape == SPR_SHAPE_MESH) warm = warm_up(g, g->item_geom[i]);
  for (int t = 0; t < gm->nterr && warm == 0; t++) {
    const Terrain* tr = &gm->terr[t];
    if (tr->shape == SPR_SHAPE_MESH) warm = warm_up(g, g->terr_geom[t]);
    if (tr->shape == SPR_SHAPE_HEIGHTFIELD && gm->nitem > 0) {
      double R[9];
      m3_mul(R, tr->R, hf_rot);
      warm = warm_up_hfield(g, g->terr_geom[t], tr, R, gm->item_radius, g->hfd[t]);
    }
  }
  if (g->lock) pthread_mutex_unlock(&g_trimesh_lock);
  if (warm) {
    g->broken = 1;
    goto nomem;
  }
  return g;
nomem:
  spr__err(err, errsz, "out of memory (ODE geoms and contact buffers)");
  spr__geom_data_free(g);
  return NULL;
}

void spr__geom_data_free(struct sprGeomData* g) {
  if (!g) return;
  if (g->broken) goto own; // ODE threw: its objects may hold dangling buffers, destroying them could crash
  if (g->space) dSpaceDestroy(g->space); // cleanup is off: the geoms are destroyed below
  for (int i = 0; g->item_geom && i < g->nitem; i++)
    if (g->item_geom[i]) dGeomDestroy(g->item_geom[i]);
  for (int i = 0; g->terr_geom && i < g->nterr; i++)
    if (g->terr_geom[i]) dGeomDestroy(g->terr_geom[i]);
  for (int i = 0; g->tmd && i < g->nitem + g->nterr; i++)
    if (g->tmd[i]) dGeomTriMeshDataDestroy(g->tmd[i]);
  for (int i = 0; g->hfd && i < g->nterr; i++)
    if (g->hfd[i]) dGeomHeightfieldDataDestroy(g->hfd[i]);
  for (int i = 0; g->hf_probe && i < g->nitem; i++)
    if (g->hf_probe[i]) dGeomDestroy(g->hf_probe[i]);
  if (g->plane) dGeomDestroy(g->plane);
own:
  free(g->hf_probe);
  free(g->item_geom);
  free(g->terr_geom);
  free(g->tmd);
  free(g->hfd);
  free(g->raw);
  free(g->raw_item);
  free(g->raw_other);
  free(g->scratch);
  free(g->cur);
  free(g->prev);
  free(g->used);
  free(g->out);
  free(g->out_item);
  free(g->out_other);
  free(g->grp);
  free(g->grp_tri);
  free(g);
}

void spr__geom_data_reset(const sprModel* m, struct sprGeomData* g) {
  (void)m;
  g->ncur = g->nprev = g->nshow = 0;
  g->show = g->cur;
}

void spr__geom_data_copy(const sprModel* m, struct sprGeomData* dst, const struct sprGeomData* src) {
  (void)m;
  memcpy(dst->prev, src->prev, (size_t)src->nprev * sizeof(GContact));
  memcpy(dst->cur, src->cur, (size_t)src->ncur * sizeof(GContact));
  dst->nprev = src->nprev;
  dst->ncur = src->ncur;
  dst->nshow = src->nshow;
  dst->show = src->show == src->prev ? dst->prev : dst->cur;
}

// ---------------------------------------------------------------- collision

static int pair_allowed(const struct sprGeomModel* gm, int a, int b) {
  for (int p = 0; p < gm->npair; p++)
    if ((gm->pair[2 * p] == a && gm->pair[2 * p + 1] == b) || (gm->pair[2 * p] == b && gm->pair[2 * p + 1] == a))
      return 1;
  return 0;
}

// Whether robot item i reaches into height field t's samples. ODE's collider (dCollideHeightfield)
// poses the geom in the grid's frame, takes its AABB there and asserts (aborts the process) when
// that AABB starts at the grid's far edge to within rounding: its clamped cell range is then
// empty. The same pose, on a copy of the geom, gives the same AABB; a geom that overlaps the
// grid by less than 1e-9 of its size has no cell to touch and is left out.
static int hf_touch(struct sprGeomData* g, int i, int t) {
  const Terrain* tr = &g->gm->terr[t];
  const dReal *hp = dGeomGetPosition(g->terr_geom[t]), *hR = dGeomGetRotation(g->terr_geom[t]);
  const dReal *op = dGeomGetPosition(g->item_geom[i]), *oR = dGeomGetRotation(g->item_geom[i]);
  const double W = (tr->nx - 1) * tr->dx, D = (tr->ny - 1) * tr->dy; // as spr__ode_hfield_data gave them
  dVector3 d = {op[0] - hp[0], op[1] - hp[1], op[2] - hp[2], 0}, p;
  dMatrix3 R;
  dMultiply1_331(p, hR, d);
  dMultiply1_333(R, hR, oR);
  dGeomSetPosition(g->hf_probe[i], p[0] + W / 2, p[1], p[2] + D / 2);
  dGeomSetRotation(g->hf_probe[i], R);
  dReal bb[6];
  dGeomGetAABB(g->hf_probe[i], bb);
  return bb[0] < W * (1 - 1e-9) && bb[4] < D * (1 - 1e-9);
}

// dSpaceCollide's callback: one candidate pair from the broadphase
static void near_cb(void* user, dGeomID a, dGeomID b) {
  struct sprGeomData* g = user;
  const struct sprGeomModel* gm = g->gm;
  intptr_t ca = (intptr_t)dGeomGetData(a), cb = (intptr_t)dGeomGetData(b);
  if (ca < 0 && cb < 0) return;
  int item, other;
  dGeomID o1, o2;
  if (ca > 0 && cb > 0) {
    int ia = (int)ca - 1, ib = (int)cb - 1;
    if (ia > ib) {
      int t = ia;
      ia = ib;
      ib = t;
    }
    if (gm->item[ia].body == gm->item[ib].body || !pair_allowed(gm, gm->item[ia].body, gm->item[ib].body)) return;
    item = ia;
    other = -1 - ib;
    o1 = g->item_geom[ia];
    o2 = g->item_geom[ib];
  } else {
    item = (int)(ca > 0 ? ca : cb) - 1;
    other = (int)(-(ca > 0 ? cb : ca)) - 1;
    o1 = g->item_geom[item];
    o2 = g->terr_geom[other];
    if (gm->terr[other].shape == SPR_SHAPE_HEIGHTFIELD && !hf_touch(g, item, other)) return;
  }
  if (g->broken) return;
  int room = g->capacity - g->nraw;
  if (room <= 0) {
    const int all = spr__ode_collide(o1, o2, COUNT_SCRATCH, g->scratch, sizeof(dContactGeom));
    if (all < 0) g->broken = 1;
    g->overflow += all > 0 ? all : 0;
    return;
  }
  if (room > 0xffff) room = 0xffff;
  int n = spr__ode_collide(o1, o2, room, g->raw + g->nraw, sizeof(dContactGeom));
  if (n < 0) {
    g->broken = 1;
    return;
  }
  if (n == room) {
    // the buffer may have cut this pair short: count what it really has
    int all = spr__ode_collide(o1, o2, COUNT_SCRATCH, g->scratch, sizeof(dContactGeom));
    if (all < 0) g->broken = 1;
    if (all > n) g->overflow += all - n;
  }
  for (int k = 0; k < n; k++) {
    g->raw_item[g->nraw + k] = item;
    g->raw_other[g->nraw + k] = other;
  }
  g->nraw += n;
}

// velocity of body b's material point at world point p
static void point_velocity(const sprData* d, int b, const double* p, double* v) {
  double arm[3], t[3];
  v3_sub(arm, p, d->body_xcom + 3 * b);
  v3_cross(t, d->body_omega + 3 * b, arm);
  v3_add(v, d->body_vcom + 3 * b, t);
}

static void apply_force(sprData* d, int b, const double* p, const double* F, double sign) {
  double arm[3], t[3], f[3];
  v3_scale(f, F, sign);
  v3_sub(arm, p, d->body_xcom + 3 * b);
  double* w = d->priv->xfrc + 6 * b;
  v3_add(w, w, f);
  v3_cross(t, arm, f);
  v3_add(w + 3, w + 3, t);
}

static void tangential(double* o, const double* v, const double* n) {
  double vn = v3_dot(v, n);
  o[0] = v[0] - vn * n[0];
  o[1] = v[1] - vn * n[1];
  o[2] = v[2] - vn * n[2];
}

// ---------------------------------------------------------------- coplanar triangles as one plane
//
// ODE collides a geom with a mesh one triangle at a time, and each triangle reports its own part
// of the touch: a box face clipped to the triangle gives the corners over it plus the points where
// the triangle's edges cross the face; a sphere near a shared edge gets a second, tilted contact
// from the neighbour; a small piece of a triangle under a face may give a single point. On a mesh
// that is a plane this puts force along shared edges and vertices where the plane has none, and
// misses some the plane has (a symmetric box sliding down a two-triangle ramp yawed and drifted
// sideways). The rule, exact for coplanar triangles:
//   for a primitive (sphere, box, capsule, cylinder) against a terrain mesh, the pair's contacts
//   are grouped by the plane of the triangle that reported each (ODE's side2): triangles whose
//   normals agree within kCoplanar and whose offsets agree within kCoplanar times the geom's
//   size are one plane. Each group is replaced by
//   - the geom's contacts with that plane (ODE's primitive-plane collider: the analytic shape's
//     own points, normals and depths) whose point lies over the flat patch of one of the group's
//     triangles (the coplanar triangles joined to it by shared edges; within 1e-9 of the geom's
//     size), and
//   - the group's own contacts that lie on an edge where the flat patch ends (the mesh's border,
//     or a crease: an edge not shared with a coplanar triangle), within 1e-3 of the geom's size
//     (ODE places a touch's point up to about 1e-5 m off): there the plane's contacts stop.
// So over a flat patch the contacts are the plane's, and so are the forces and moments; a contact
// whose triangle ODE does not name, and every other pair, stay as ODE reports them. This runs
// before the stick-slip matching, which therefore only ever sees the merged set.

static double item_reach(const GeomItem* it) {
  const double* s = it->size;
  if (it->kind == GI_POINT_ELEMENT) return 0;
  switch (it->shape) {
    case SPR_SHAPE_SPHERE: return s[0];
    case SPR_SHAPE_BOX: return 0.5 * sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    case SPR_SHAPE_CAPSULE: return s[0] + 0.5 * s[1];
    case SPR_SHAPE_CYLINDER: return sqrt(s[0] * s[0] + 0.25 * s[1] * s[1]);
    default: return 0; // a link mesh: its contacts stay as ODE reports them
  }
}

// p lies over the flat patch of triangle i: a walk from i towards p, across edges shared with
// coplanar triangles only, ends in a triangle that has p on the inner side of its three edges
// (tol outside allowed). Short: p is within the geom's reach of where ODE found the touch.
static int over_patch(const Terrain* tr, int i, const double* p, double tol) {
  for (int step = 0; step < 64; step++) {
    const double *w = tr->twv + 9 * i, *n = tr->tplane + 4 * i;
    int across = -1, outside = 0;
    double worst = 0;
    for (int k = 0; k < 3; k++) {
      double e[3], q[3], c[3];
      v3_sub(e, w + 3 * ((k + 1) % 3), w + 3 * k);
      v3_sub(q, p, w + 3 * k);
      v3_cross(c, e, q);
      const double s = v3_dot(c, n) / v3_norm(e); // signed distance inside edge k
      if (s >= -tol) continue;
      outside = 1;
      if (tr->tflat[3 * i + k] && s < worst) {
        worst = s;
        across = k;
      }
    }
    if (!outside) return 1;
    if (across < 0) return 0; // past the patch's edge
    i = tr->tnbr[3 * i + across];
  }
  return 0;
}

// p lies (within tol, in the plane) on an edge of triangle i that no coplanar triangle shares
static int on_patch_edge(const Terrain* tr, int i, const double* p, double tol) {
  const double *w = tr->twv + 9 * i, *n = tr->tplane + 4 * i;
  for (int k = 0; k < 3; k++) {
    if (tr->tflat[3 * i + k]) continue;
    double e[3], q[3], c[3];
    v3_sub(e, w + 3 * ((k + 1) % 3), w + 3 * k);
    v3_sub(q, p, w + 3 * k);
    v3_cross(c, e, q);
    const double L = v3_norm(e), s = v3_dot(q, e) / L;
    if (fabs(v3_dot(c, n)) <= tol * L && s >= -tol && s <= L + tol) return 1;
  }
  return 0;
}

static void emit(struct sprGeomData* g, int* n, const dContactGeom* c, int item, int other) {
  if (*n == g->capacity) {
    g->overflow++;
    return;
  }
  g->out[*n] = *c;
  g->out_item[*n] = item;
  g->out_other[*n] = other;
  (*n)++;
}

// raw contacts k0 .. k1 - 1 are one primitive-mesh pair: append the merged set to g->out
static void merge_mesh_pair(struct sprGeomData* g, int k0, int k1, int* nout) {
  const struct sprGeomModel* gm = g->gm;
  const int item = g->raw_item[k0], other = g->raw_other[k0];
  const Terrain* tr = &gm->terr[other];
  const double L = item_reach(&gm->item[item]);
  int ng = 0;
  for (int k = k0; k < k1; k++) {
    const int tri = g->raw[k].side2;
    g->grp[k] = -1;
    if (tri < 0 || tri >= tr->ntri) {
      emit(g, nout, &g->raw[k], item, other);
      continue;
    }
    const double* pt = tr->tplane + 4 * tri;
    int j = 0;
    for (; j < ng; j++) {
      const double* pj = tr->tplane + 4 * g->grp_tri[j];
      if (normals_parallel(pj, pt) && fabs(pj[3] - pt[3]) <= kCoplanar * L) break;
    }
    if (j == ng) g->grp_tri[ng++] = tri;
    g->grp[k] = j;
  }
  for (int j = 0; j < ng; j++) {
    const double* pl = tr->tplane + 4 * g->grp_tri[j];
    int first = k0;
    while (g->grp[first] != j) first++;
    // the plane faces the geom as the group's contact normal closest to the plane's does (ODE
    // adds edge contacts with normals across the face); the solid side is below it
    double best = 0;
    for (int k = first; k < k1; k++)
      if (g->grp[k] == j && fabs(v3_dot(pl, g->raw[k].normal)) > fabs(best)) best = v3_dot(pl, g->raw[k].normal);
    const double sg = best >= 0 ? 1.0 : -1.0;
    dGeomPlaneSetParams(g->plane, sg * pl[0], sg * pl[1], sg * pl[2], sg * pl[3]);
    int nq = spr__ode_collide(g->item_geom[item], g->plane, COUNT_SCRATCH, g->scratch, sizeof(dContactGeom));
    if (nq < 0) g->broken = 1, nq = 0;
    for (int q = 0; q < nq; q++)
      for (int k = first; k < k1; k++)
        if (g->grp[k] == j && over_patch(tr, g->raw[k].side2, g->scratch[q].pos, 1e-9 * L)) {
          g->scratch[q].side2 = g->raw[k].side2;
          emit(g, nout, &g->scratch[q], item, other);
          break;
        }
    for (int k = first; k < k1; k++)
      if (g->grp[k] == j && on_patch_edge(tr, g->raw[k].side2, g->raw[k].pos, 1e-3 * L))
        emit(g, nout, &g->raw[k], item, other);
  }
}

// every pair's raw contacts through the coplanar rule where it applies (g->raw replaced)
static void merge_coplanar(struct sprGeomData* g) {
  const struct sprGeomModel* gm = g->gm;
  int n = 0;
  for (int k0 = 0, k1; k0 < g->nraw; k0 = k1) {
    const int item = g->raw_item[k0], other = g->raw_other[k0];
    for (k1 = k0 + 1; k1 < g->nraw && g->raw_item[k1] == item && g->raw_other[k1] == other;) k1++;
    if (other >= 0 && gm->terr[other].shape == SPR_SHAPE_MESH && item_reach(&gm->item[item]) > 0)
      merge_mesh_pair(g, k0, k1, &n);
    else
      for (int k = k0; k < k1; k++) emit(g, &n, &g->raw[k], item, other);
  }
  memcpy(g->raw, g->out, (size_t)n * sizeof *g->raw);
  memcpy(g->raw_item, g->out_item, (size_t)n * sizeof *g->raw_item);
  memcpy(g->raw_other, g->out_other, (size_t)n * sizeof *g->raw_other);
  g->nraw = n;
}

static int finite9(const double* R) {
  for (int k = 0; k < 9; k++)
    if (!isfinite(R[k])) return 0;
  return 1;
}

int spr__geom_compute(const sprModel* m, sprData* d, sprRates* r, int update_modes) {
  const struct sprGeomModel* gm = m->priv->cgeom;
  struct sprGeomData* g = d->priv->cgeom;
  double* quad = &d->priv->quad[QUAD_D_GROUND];
  if (!g_ode_thread_ready) ode_ready();
  if (g->broken) {
    snprintf(d->error, sizeof d->error,
             "at t = %.9g s: ODE's collision library ran out of memory earlier in this data; make a new one", d->time);
    return -1;
  }
  // 1. place the robot's geoms
  for (int i = 0; i < gm->nitem; i++) {
    const GeomItem* it = &gm->item[i];
    const double* R = d->body_xrot + 9 * it->body;
    double p[3], Rw[9];
    m3_mulv(p, R, it->pos);
    v3_add(p, p, d->body_xpos + 3 * it->body);
    // ODE asserts on a NaN pose (a height field's cell range) and its int cell indices overflow
    // far away: a diverged state stops here, named
    const double far = fmax(fabs(p[0]), fmax(fabs(p[1]), fabs(p[2])));
    if (!(far <= SPR__WORLD_MAX) || !v3_finite(p) || !finite9(R)) { // (fmax drops a NaN)
      snprintf(d->error, sizeof d->error,
               "at t = %.9g s: geom '%s' of body '%s' is at (%g, %g, %g) m, %s: the state diverged", d->time, it->name,
               m->body_name[it->body], p[0], p[1], p[2],
               v3_finite(p) && far > SPR__WORLD_MAX ? "beyond 1e6 m from the origin" : "not a finite pose");
      return -1;
    }
    if (it->kind == GI_POINT_ELEMENT) {
      const double* up = gm->up;
      const double L = gm->opt.point_reach;
      dGeomRaySet(g->item_geom[i], p[0] + L * up[0], p[1] + L * up[1], p[2] + L * up[2], -up[0], -up[1], -up[2]);
    } else {
      m3_mul(Rw, R, it->R);
      set_pose(g->item_geom[i], p, Rw);
    }
  }
  for (int c = 0; c < m->ncontact; c++) {
    d->con_depth[c] = 0;
    d->con_fn[c] = 0;
    v3_set(d->con_force + 3 * c, 0, 0, 0);
    d->con_mode[c] = SPR_CONTACT_NONE;
    const double* R = d->body_xrot + 9 * m->con_body[c];
    m3_mulv(d->con_point + 3 * c, R, m->con_pos + 3 * c);
    v3_add(d->con_point + 3 * c, d->con_point + 3 * c, d->body_xpos + 3 * m->con_body[c]);
  }
  // 2. collide
  g->nraw = 0;
  g->overflow = 0;
  if (g->lock) pthread_mutex_lock(&g_trimesh_lock);
  if (spr__ode_space_collide(g->space, g, near_cb)) g->broken = 1;
  if (g->lock) pthread_mutex_unlock(&g_trimesh_lock);
  if (gm->has_mesh && g->overflow == 0 && !g->broken) merge_coplanar(g);
  if (g->broken) {
    snprintf(d->error, sizeof d->error, "at t = %.9g s: out of memory in ODE's collision library", d->time);
    return -1;
  }
  if (g->overflow > 0) {
    snprintf(
        d->error, sizeof d->error,
        "contact buffer overflow at t = %.9g s: %d contacts found, at least %d more did not fit (capacity %d); raise "
        "the capacity (sprGeomOptions.capacity, <sprung:collision capacity=...>, --contact-capacity)",
        d->time, g->nraw, g->overflow, g->capacity);
    return -1;
  }
  // 2b. one touch reported by several triangles (a sphere over a mesh vertex, a box corner on a
  // triangle edge) is one contact: of contacts of one pair closer than match_distance / 2 with
  // normals within 2.6 deg, the deepest is kept
  {
    const double mr2 = 0.25 * gm->opt.match_distance * gm->opt.match_distance;
    int n = 0;
    for (int k = 0; k < g->nraw; k++) {
      const dContactGeom* a = &g->raw[k];
      int dup = -1;
      for (int j = n - 1; j >= 0 && g->raw_item[j] == g->raw_item[k] && g->raw_other[j] == g->raw_other[k]; j--) {
        const dContactGeom* b = &g->raw[j];
        double dx = a->pos[0] - b->pos[0], dy = a->pos[1] - b->pos[1], dz = a->pos[2] - b->pos[2];
        double nn = a->normal[0] * b->normal[0] + a->normal[1] * b->normal[1] + a->normal[2] * b->normal[2];
        if (dx * dx + dy * dy + dz * dz < mr2 && nn > 0.999) {
          dup = j;
          break;
        }
      }
      if (dup >= 0) {
        if (a->depth > g->raw[dup].depth) g->raw[dup] = *a;
        continue;
      }
      g->raw[n] = *a;
      g->raw_item[n] = g->raw_item[k];
      g->raw_other[n] = g->raw_other[k];
      n++;
    }
    g->nraw = n;
  }
  // 3. forces, with each contact matched to the last step's
  memset(g->used, 0, (size_t)g->nprev);
  const double md2 = gm->opt.match_distance * gm->opt.match_distance;
  g->ncur = 0;
  for (int k = 0; k < g->nraw; k++) {
    const dContactGeom* cg = &g->raw[k];
    const int item = g->raw_item[k], other = g->raw_other[k];
    const GeomItem* it = &gm->item[item];
    const int b = it->body;
    double n[3] = {cg->normal[0], cg->normal[1], cg->normal[2]};
    double pc[3], depth;
    if (it->kind == GI_POINT_ELEMENT) {
      // the ray's hit is on the surface above the point: penetration along the surface normal
      double hit[3] = {cg->pos[0], cg->pos[1], cg->pos[2]}, t[3];
      const double* R = d->body_xrot + 9 * b;
      m3_mulv(pc, R, it->pos);
      v3_add(pc, pc, d->body_xpos + 3 * b);
      v3_sub(t, hit, pc);
      depth = v3_dot(t, n);
    } else {
      pc[0] = cg->pos[0];
      pc[1] = cg->pos[1];
      pc[2] = cg->pos[2];
      depth = cg->depth;
    }
    if (!(depth > 0)) continue;
    GContact* c = &g->cur[g->ncur++];
    c->item = item;
    c->other = other;
    v3_copy(c->pos, pc);
    v3_copy(c->normal, n);
    c->depth = depth;
    {
      double t[3];
      v3_sub(t, pc, d->body_xpos + 3 * b);
      m3_tmulv(c->pbody, d->body_xrot + 9 * b, t);
    }
    int best = -1;
    double bd = md2;
    for (int j = 0; j < g->nprev; j++) {
      const GContact* q = &g->prev[j];
      if (g->used[j] || q->item != item || q->other != other) continue;
      double t[3];
      v3_sub(t, q->pos, pc);
      double d2 = v3_dot(t, t);
      if (d2 <= bd) {
        bd = d2;
        best = j;
      }
    }
    if (best >= 0) {
      const GContact* q = &g->prev[best];
      g->used[best] = 1;
      c->mode = q->mode;
      v3_copy(c->anchor, q->anchor);
      v3_copy(c->vt_last, q->vt_last);
      // A mesh touches at its vertices: when a neighbouring vertex takes over from the one that
      // left (another material point, within match_distance), it inherits the stiction spring's
      // stretch, not its world anchor, which would stretch the spring by the vertices' spacing
      // and push energy into the robot. The same vertex (the same point in the body frame, to
      // round-off) keeps the anchor, so stiction still holds it.
      double dp[3];
      v3_sub(dp, c->pbody, q->pbody);
      if (it->shape == SPR_SHAPE_MESH && v3_dot(dp, dp) > 1e-18 * (1 + v3_dot(c->pbody, c->pbody))) {
        double stretch[3];
        v3_sub(stretch, q->anchor, q->pos);
        v3_add(c->anchor, pc, stretch);
      }
    } else {
      c->mode = SPR_CONTACT_NONE;
      v3_set(c->anchor, 0, 0, 0);
      v3_set(c->vt_last, 0, 0, 0);
    }
    double v[3];
    point_velocity(d, b, pc, v);
    int b2 = -1;
    if (other < 0) {
      double v2[3];
      b2 = gm->item[-1 - other].body;
      point_velocity(d, b2, pc, v2);
      v3_sub(v, v, v2);
    }
    spr__contact_law(it->params, depth, n, pc, v, &c->mode, c->anchor, c->vt_last, update_modes, r, quad, c->force,
                     &c->fn);
    apply_force(d, b, pc, c->force, 1.0);
    if (b2 >= 0) apply_force(d, b2, pc, c->force, -1.0);
    if (it->kind != GI_GEOM) {
      const int e = it->index;
      v3_add(d->con_force + 3 * e, d->con_force + 3 * e, c->force);
      d->con_fn[e] += c->fn;
      if (depth > d->con_depth[e]) {
        d->con_depth[e] = depth;
        d->con_mode[e] = c->mode;
        v3_copy(d->con_point + 3 * e, pc);
        v3_addscl(d->con_point + 3 * e, n, depth); // on the other surface
      }
    }
  }
  g->show = g->cur;
  g->nshow = g->ncur;
  // 4. the step's end: a sticking contact without a successor lifted off; the set persists
  if (update_modes) {
    for (int j = 0; j < g->nprev; j++) {
      const GContact* q = &g->prev[j];
      const sprContactParams* p = gm->item[q->item].params;
      if (g->used[j] || q->mode != SPR_CONTACT_STICK || p->friction != SPR_FRICTION_STICK_SLIP) continue;
      const int b = gm->item[q->item].body;
      double pw[3], t[3], off[3];
      m3_mulv(pw, d->body_xrot + 9 * b, q->pbody);
      v3_add(pw, pw, d->body_xpos + 3 * b);
      v3_sub(t, pw, q->anchor);
      tangential(off, t, q->normal);
      *quad += 0.5 * p->k_t * v3_dot(off, off);
    }
    GContact* t = g->prev;
    g->prev = g->cur;
    g->cur = t;
    g->nprev = g->ncur;
    g->show = g->prev;
  }
  return 0;
}

// The mass a link geom's contact pushes against: its body and every body welded to it by fixed
// joints move as one rigid body (a foot link on a fixed joint below the calf is the calf's).
// INFINITY for a body welded to the world through a fixed root.
static double welded_mass(const sprModel* m, int b) {
  int r = b;
  while (r > 0 && m->jnt_type[r] == SPR_JOINT_FIXED) r = m->body_parent[r];
  if (r == 0 && m->root_type == SPR_ROOT_FIXED) return INFINITY;
  double mass = 0;
  for (int i = 0; i < m->nbody; i++) {
    int g = i;
    while (g > 0 && m->jnt_type[g] == SPR_JOINT_FIXED) g = m->body_parent[g];
    if (g == r) mass += m->body_mass[i];
  }
  return mass;
}

// a geom's largest extent, m (its bounding box for a mesh)
static double geom_extent(const GeomItem* it) {
  switch (it->shape) {
    case SPR_SHAPE_SPHERE: return 2 * it->size[0];
    case SPR_SHAPE_BOX: return fmax(it->size[0], fmax(it->size[1], it->size[2]));
    case SPR_SHAPE_CAPSULE: return 2 * it->size[0] + it->size[1];
    case SPR_SHAPE_CYLINDER: return fmax(2 * it->size[0], it->size[1]);
    default: break;
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int k = 0; k < it->nvert; k++)
    for (int a = 0; a < 3; a++) lo[a] = fmin(lo[a], it->vert[3 * k + a]), hi[a] = fmax(hi[a], it->vert[3 * k + a]);
  return it->nvert ? fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2])) : 0;
}

// The time-step rule for link geoms: a geom's contact vibrates against its welded mass (above),
// split over four corners unless it is a sphere. A geom whose welded mass is under 1 % of the
// model's and whose extent is under 5 mm (a sensor's box) is left out: it carries no load that
// matters to the motion, and its own vibration would set a step hundreds of times smaller than
// the feet need. Contact elements (spheres, points) keep their body's mass, as before.
void spr__geom_max_frequency(const sprModel* m, double* wmax, const char** which) {
  const struct sprGeomModel* gm = m->priv->cgeom;
  for (int i = 0; i < gm->ngeom; i++) {
    const GeomItem* it = &gm->item[i];
    double mass = m->body_mass[it->body];
    if (it->kind == GI_GEOM) {
      mass = welded_mass(m, it->body);
      if (!isfinite(mass)) continue; // welded to the world: it cannot vibrate
      if (mass < 0.01 * m->total_mass && geom_extent(it) < 5e-3) continue;
    }
    // a box, cylinder or mesh rests on up to four corners: four springs in parallel
    mass /= it->shape == SPR_SHAPE_SPHERE ? 1.0 : 4.0;
    double w = spr__contact_law_frequency(it->params, mass);
    if (w > *wmax) {
      *wmax = w;
      if (which) *which = it->name;
    }
  }
}

// ---------------------------------------------------------------- queries

int spr_model_has_geometry(const sprModel* m) { return m && m->priv->cgeom ? 1 : 0; }
int spr_model_geom_count(const sprModel* m) { return m && m->priv->cgeom ? m->priv->cgeom->ngeom : 0; }
int spr_model_terrain_count(const sprModel* m) { return m && m->priv->cgeom ? m->priv->cgeom->nterr : 0; }

int spr__geom_body(const sprModel* m, int geom) {
  return geom >= 0 && geom < spr_model_geom_count(m) ? m->priv->cgeom->item[geom].body : -1;
}

int spr_geom_contact_count(const sprModel* m, const sprData* d) {
  if (!m || !d || !m->priv->cgeom || !d->priv->cgeom) return 0;
  return d->priv->cgeom->nshow;
}

sprStatus spr_geom_contact(const sprModel* m, const sprData* d, int i, sprGeomContact* out) {
  if (!out || i < 0 || i >= spr_geom_contact_count(m, d)) return SPR_ERR_INVALID;
  const struct sprGeomModel* gm = m->priv->cgeom;
  const GContact* c = &d->priv->cgeom->show[i];
  const GeomItem* it = &gm->item[c->item];
  memset(out, 0, sizeof *out);
  out->body = it->body;
  out->self = c->other < 0;
  out->body2 = out->self ? gm->item[-1 - c->other].body : -1;
  out->geom = it->kind == GI_GEOM ? it->index : -1 - it->index;
  out->other = out->self ? gm->item[-1 - c->other].index : c->other;
  v3_copy(out->pos, c->pos);
  v3_copy(out->normal, c->normal);
  out->depth = c->depth;
  out->fn = c->fn;
  v3_copy(out->force, c->force);
  out->mode = c->mode;
  return SPR_OK;
}
