/* sprung — contact/terrain.c: reading terrain: the terrain file, height-field CSV grids, mesh
 * files (through the mesh loader) and the checks that refuse holes, NaNs and non-manifold meshes.
 *
 * Terrain file (`sprung ... --terrain FILE`, spr_spec_load_terrain): one element per line,
 *     TYPE key=value key=value ...        # comment
 * TYPE is plane, slope, box, sphere, capsule, cylinder, heightfield, mesh, or `none` (no ground
 * plane: with no other element, no ground at all). Keys are those of <sprung:ground>
 * (spr_terrain_def_set); vectors are written with commas (xyz=0.2,0,0.015); numbers may carry
 * units (height=3cm, slope=20deg); relative file names are taken from the terrain file's
 * directory. A line ends at \n, \r\n or a bare \r and is read whole; one longer than
 * SPR__TERRAIN_LINE_MAX, a value longer than SPR__TERRAIN_VALUE_MAX or a NUL byte is refused
 * with the file and line. Sizes are bounded by the limits in collision_priv.h. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "collision_priv.h"
#include "mathx.h"
#include "sprung/csv.h"
#include "sprung/mesh.h"
#include "sprung/units.h"

// ---------------------------------------------------------------- height fields

long spr__hf_cell_limit(double* mem_gb) {
  // the machine's memory (not what is free now: that changes while the file is read)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const double bytes = pages > 0 && page > 0 ? (double)pages * (double)page : 0;
  if (mem_gb) *mem_gb = bytes / 1e9;
  const double by_mem = bytes > 0 ? 0.5 * bytes / SPR__HF_CELL_BYTES : (double)SPR__HF_CELLS_MAX;
  return by_mem < (double)SPR__HF_CELLS_MAX ? (long)by_mem : SPR__HF_CELLS_MAX;
}

// Count the cells of a height-field CSV before parsing it, so that a grid over the limit is
// refused after one pass over its bytes instead of after gigabytes of parsed rows: each
// comma or line end of a line that is no comment ends at most one cell. -1 with the message
// (the line where the count passed the limit).
static int hf_count_cells(FILE* f, const char* path, char* err, size_t errsz) {
  double gb;
  const long limit = spr__hf_cell_limit(&gb);
  long cells = 0, line = 1;
  int c, prev = 0, first = 1, comment = 0, any = 0; // first: no non-blank character yet on this line
  while ((c = getc(f)) != EOF) {
    if (c == '\n' && prev == '\r') { // the \n of a \r\n: the line has ended already
      prev = 0;
      continue;
    }
    prev = c;
    const int end = c == '\n' || c == '\r';
    if (end) {
      cells += any && !comment;
      first = 1;
      comment = any = 0;
    } else {
      if (c == 0) {
        spr__err(err, errsz, "%s:%ld: contains a NUL byte (not a text file)", path, line);
        return -1;
      }
      if (first && c != ' ' && c != '\t') {
        first = 0;
        comment = c == '#';
      }
      any |= c != ' ' && c != '\t';
      if (c == ',' && !comment) cells++;
    }
    if (cells > limit) {
      spr__err(err, errsz,
               "%s:%ld: the height field has more than %ld cells, the limit (the smaller of %ld and what half of "
               "this machine's %.3g GB of memory holds at %d bytes a cell)",
               path, line, limit, (long)SPR__HF_CELLS_MAX, gb, SPR__HF_CELL_BYTES);
      return -1;
    }
    line += end;
  }
  if (ferror(f)) {
    spr__err(err, errsz, "height field '%s': read error: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

int spr__hfield_read_csv(const char* path, double** out, int* onx, int* ony, char* err, size_t errsz) {
  FILE* f = fopen(path, "r");
  if (!f) {
    spr__err(err, errsz, "height field '%s': cannot open: %s", path, strerror(errno));
    return -1;
  }
  // a regular file only: the count below reads it twice, and /dev/zero or a pipe never ends
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    spr__err(err, errsz, "height field '%s': not a regular file", path);
    fclose(f);
    return -1;
  }
  if (hf_count_cells(f, path, err, errsz)) {
    fclose(f);
    return -1;
  }
  if (fseek(f, 0, SEEK_SET) != 0) {
    spr__err(err, errsz, "height field '%s': cannot rewind it: %s", path, strerror(errno));
    fclose(f);
    return -1;
  }
  // rows of heights, no header; '#' comments and blank lines skipped; an empty cell, a word or
  // a ragged row is an error naming the line and column (a hole in the height field)
  sprCsv* c = spr_csv_read_stream(f, path, SPR_CSV_NO_HEADER | SPR_CSV_NUMBERS, err, errsz);
  fclose(f);
  if (!c) return -1;
  const int nx = spr_csv_ncols(c);
  const long ny = spr_csv_nrows(c);
  const double* h = spr_csv_numbers(c);
  int rc = -1;
  if (nx < 2 || ny < 2 || ny > INT_MAX / nx) {
    spr__err(err, errsz, "height field '%s': needs at least 2 x 2 heights (got %ld rows of %d)", path, ny, nx);
    goto done;
  }
  for (long k = 0; k < ny * nx; k++)
    if (!isfinite(h[k]) || fabs(h[k]) > SPR__LEN_MAX) {
      if (!isfinite(h[k]))
        spr__err(err, errsz,
                 "%s:%ld: column %d: height is %g (a hole in the height field: every cell needs a finite height)", path,
                 spr_csv_line(c, k / nx), (int)(k % nx) + 1, h[k]);
      else
        spr__err(err, errsz, "%s:%ld: column %d: height %g m is beyond the limit of %g m", path,
                 spr_csv_line(c, k / nx), (int)(k % nx) + 1, h[k], SPR__LEN_MAX);
      goto done;
    }
  double* copy = malloc((size_t)(ny * nx) * sizeof(double));
  if (!copy) {
    spr__err(err, errsz, "height field '%s': out of memory", path);
    goto done;
  }
  memcpy(copy, h, (size_t)(ny * nx) * sizeof(double));
  *out = copy;
  *onx = nx;
  *ony = (int)ny;
  rc = 0;
done:
  spr_csv_free(c);
  return rc;
}

// ---------------------------------------------------------------- meshes

typedef struct {
  int a, b; // a < b
  int fwd;  // 1 if the triangle runs a -> b
  int tri;
} Edge;

static int edge_cmp(const void* x, const void* y) {
  const Edge *e = x, *f = y;
  if (e->a != f->a) return e->a < f->a ? -1 : 1;
  if (e->b != f->b) return e->b < f->b ? -1 : 1;
  return e->tri < f->tri ? -1 : e->tri > f->tri;
}

int spr__mesh_check(const char* what, int nvert, const double* vert, int ntri, const int* tri, char* err,
                    size_t errsz) {
  for (int i = 0; i < nvert; i++)
    if (!v3_finite(vert + 3 * i)) {
      spr__err(err, errsz, "%s: vertex %d is not finite", what, i);
      return -1;
    }
  double lo[3], hi[3];
  v3_copy(lo, vert);
  v3_copy(hi, vert);
  for (int i = 1; i < nvert; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], vert[3 * i + k]);
      hi[k] = fmax(hi[k], vert[3 * i + k]);
    }
  double ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  Edge* e = malloc((size_t)3 * ntri * sizeof(Edge) + 1);
  if (!e) {
    spr__err(err, errsz, "out of memory");
    return -1;
  }
  for (int t = 0; t < ntri; t++) {
    const int* v = tri + 3 * t;
    for (int k = 0; k < 3; k++)
      if (v[k] < 0 || v[k] >= nvert) {
        spr__err(err, errsz, "%s: triangle %d uses vertex %d, but the mesh has %d vertices", what, t, v[k], nvert);
        free(e);
        return -1;
      }
    double ab[3], ac[3], c[3];
    v3_sub(ab, vert + 3 * v[1], vert + 3 * v[0]);
    v3_sub(ac, vert + 3 * v[2], vert + 3 * v[0]);
    v3_cross(c, ab, ac);
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || !(v3_norm(c) > 1e-20 * ext * ext)) {
      spr__err(err, errsz, "%s: triangle %d (vertices %d %d %d) is degenerate (zero area)", what, t, v[0], v[1], v[2]);
      free(e);
      return -1;
    }
    for (int k = 0; k < 3; k++) {
      int p = v[k], q = v[(k + 1) % 3];
      Edge* x = &e[3 * t + k];
      x->a = p < q ? p : q;
      x->b = p < q ? q : p;
      x->fwd = p < q;
      x->tri = t;
    }
  }
  qsort(e, (size_t)3 * ntri, sizeof(Edge), edge_cmp);
  int rc = 0;
  for (int i = 0; i < 3 * ntri && rc == 0;) {
    int j = i;
    while (j < 3 * ntri && e[j].a == e[i].a && e[j].b == e[i].b) j++;
    if (j - i > 2) {
      spr__err(err, errsz, "%s is not manifold: edge %d-%d is shared by %d triangles (%d, %d, %d, ...)", what, e[i].a,
               e[i].b, j - i, e[i].tri, e[i + 1].tri, e[i + 2].tri);
      rc = -1;
    } else if (j - i == 2 && e[i].fwd == e[i + 1].fwd) {
      spr__err(err, errsz,
               "%s is not manifold: triangles %d and %d run the same way along edge %d-%d (inconsistent winding or a "
               "fold)",
               what, e[i].tri, e[i + 1].tri, e[i].a, e[i].b);
      rc = -1;
    }
    i = j;
  }
  free(e);
  return rc;
}

int spr__mesh_file(sprSpec* s, const char* path, const double* scale, int* nvert, double** vert, int* ntri, int** tri,
                   char* err, size_t errsz) {
  sprMesh mesh;
  memset(&mesh, 0, sizeof mesh);
  char msg[512];
  double sc[3] = {scale[0], scale[1], scale[2]};
  // its sub-resources (a glTF's .bin) from its own folder only, each listed in the spec's files
  sprMeshOptions mo = spr_mesh_options_default();
  mo.spec = s;
  if (spr_mesh_load_opt(path, sc, &mo, &mesh, msg, sizeof msg) != SPR_OK) {
    spr__err(err, errsz, "%s", msg);
    return -1;
  }
  *nvert = mesh.nvert;
  *ntri = mesh.ntri;
  *vert = malloc((size_t)3 * mesh.nvert * sizeof(double) + 1);
  *tri = malloc((size_t)3 * mesh.ntri * sizeof(int) + 1);
  if (!*vert || !*tri) {
    free(*vert);
    free(*tri);
    spr_mesh_free(&mesh);
    spr__err(err, errsz, "out of memory");
    return -1;
  }
  memcpy(*vert, mesh.vert, (size_t)3 * mesh.nvert * sizeof(double));
  memcpy(*tri, mesh.tri, (size_t)3 * mesh.ntri * sizeof(int));
  spr_mesh_free(&mesh);
  return 0;
}

// ---------------------------------------------------------------- element text

// read up to max numbers separated by commas or spaces, each with an optional unit fitting
// unit; returns the count, -1 on junk, -2 out of memory (a copy: values of any length)
static int read_vec(const char* s, const char* unit, double* out, int max) {
  char* buf = spr__strdup(s);
  if (!buf) return -2;
  int k = 0;
  char* save = NULL;
  for (char* t = strtok_r(buf, ", \t", &save); t; t = strtok_r(NULL, ", \t", &save)) {
    char msg[128];
    if (k == max || spr_parse_quantity(t, unit, &out[k], msg, sizeof msg) != SPR_OK || !isfinite(out[k])) {
      k = -1;
      break;
    }
    k++;
  }
  free(buf);
  return k;
}

sprStatus spr_terrain_def_set(sprGeomDef* g, const char* key, const char* value, char* err, size_t errsz) {
  if (!g || !key || !value) return SPR_ERR_INVALID;
  char msg[256];
  if (!strcmp(key, "type")) {
    static const struct {
      const char* n;
      sprShape s;
    } T[] = {{"plane", SPR_SHAPE_PLANE},
             {"slope", SPR_SHAPE_PLANE},
             {"box", SPR_SHAPE_BOX},
             {"sphere", SPR_SHAPE_SPHERE},
             {"capsule", SPR_SHAPE_CAPSULE},
             {"cylinder", SPR_SHAPE_CYLINDER},
             {"heightfield", SPR_SHAPE_HEIGHTFIELD},
             {"mesh", SPR_SHAPE_MESH}};
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
      if (!strcmp(value, T[i].n)) {
        g->shape = T[i].s;
        return SPR_OK;
      }
    spr__err(err, errsz,
             "terrain type '%s' is unknown (plane, slope, box, sphere, capsule, cylinder, heightfield, mesh, none)",
             value);
    return SPR_ERR_INVALID;
  }
  if (!strcmp(key, "file")) {
    g->file = value;
    return SPR_OK;
  }
  if (!strcmp(key, "name")) {
    g->name = value;
    return SPR_OK;
  }
  struct {
    const char* k;
    double* v;
    int n;
    const char* unit;
  } V[] = {{"xyz", g->pos, 3, "m"},        {"pos", g->pos, 3, "m"},   {"rpy", g->rpy, 3, "rad"},
           {"normal", g->normal, 3, NULL}, {"size", g->size, 3, "m"}, {"scale", g->scale, 3, NULL}};
  for (size_t i = 0; i < sizeof V / sizeof V[0]; i++) {
    if (strcmp(key, V[i].k)) continue;
    double tmp[3];
    int n = read_vec(value, V[i].unit, tmp, 3);
    int ok = n == V[i].n || (!strcmp(key, "size") && n >= 1) || (!strcmp(key, "scale") && n == 1);
    if (n == -2) {
      spr__err(err, errsz, "terrain %s: out of memory", key);
      return SPR_ERR_NOMEM;
    }
    if (n < 0 || !ok) {
      spr__err(err, errsz, "terrain %s=\"%.80s%s\": expected %d numbers", key, value, strlen(value) > 80 ? "..." : "",
               V[i].n);
      return SPR_ERR_INVALID;
    }
    for (int k = 0; k < n; k++) V[i].v[k] = tmp[k];
    if (!strcmp(key, "scale") && n == 1) V[i].v[1] = V[i].v[2] = tmp[0];
    return SPR_OK;
  }
  struct {
    const char* k;
    double* v;
    const char* unit;
  } S[] = {{"height", &g->height, "m"},
           {"dx", &g->hf_dx, "m"},
           {"dy", &g->hf_dy, "m"},
           {"radius", &g->size[0], "m"},
           {"length", &g->size[1], "m"}};
  for (size_t i = 0; i < sizeof S / sizeof S[0]; i++) {
    if (strcmp(key, S[i].k)) continue;
    if (spr_parse_quantity(value, S[i].unit, S[i].v, msg, sizeof msg) != SPR_OK) {
      spr__err(err, errsz, "terrain %s: %s", key, msg);
      return SPR_ERR_INVALID;
    }
    return SPR_OK;
  }
  if (!strcmp(key, "slope")) {
    double a;
    if (spr_parse_quantity(value, "rad", &a, msg, sizeof msg) != SPR_OK) {
      spr__err(err, errsz, "terrain slope: %s", msg);
      return SPR_ERR_INVALID;
    }
    sprGroundDef s = spr_ground_def_slope(a);
    g->shape = SPR_SHAPE_PLANE;
    v3_copy(g->normal, s.normal);
    return SPR_OK;
  }
  spr__err(err, errsz,
           "unknown terrain key '%s' (type, name, xyz, rpy, size, radius, length, normal, height, slope, file, scale, "
           "dx, dy)",
           key);
  return SPR_ERR_INVALID;
}

// ---------------------------------------------------------------- the terrain file

// One line of a terrain file, read whole into a growing buffer: it ends at \n, \r\n or a bare
// \r. 1 with the line, 0 at the end of the file, -1 out of memory, -2 longer than
// SPR__TERRAIN_LINE_MAX (the rest of that line is not read), -3 a NUL byte.
static int terrain_line(FILE* f, char** buf, size_t* cap) {
  size_t n = 0;
  int c, any = 0;
  while ((c = getc(f)) != EOF) {
    any = 1;
    if (c == '\n') break;
    if (c == '\r') {
      int d = getc(f);
      if (d != '\n' && d != EOF) ungetc(d, f);
      break;
    }
    if (c == 0) return -3;
    if (n + 1 >= SPR__TERRAIN_LINE_MAX) return -2;
    if (n + 1 >= *cap) {
      size_t nc = *cap ? 2 * *cap : 256;
      char* b = realloc(*buf, nc);
      if (!b) return -1;
      *buf = b;
      *cap = nc;
    }
    (*buf)[n++] = (char)c;
  }
  if (!any) return 0;
  if (!*buf) {
    if (!(*buf = malloc(*cap = 256))) return -1;
  }
  (*buf)[n] = 0;
  return 1;
}

sprStatus spr_spec_load_terrain(sprSpec* s, const char* path) {
  // a spec call: the reason goes into the spec's error (spr_spec_error), or the log without a spec
  char* err = s ? s->error : NULL;
  const size_t errsz = s ? sizeof s->error : 0;
  if (!s || !path) {
    spr__fail(err, errsz, SPR_ERR_INVALID, "spr_spec_load_terrain: no spec or no path");
    return SPR_ERR_INVALID;
  }
  if (spr_spec_add_file(s, path) != SPR_OK) {
    spr__err(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  FILE* f = fopen(path, "r");
  if (!f) {
    spr__err(err, errsz, "cannot open terrain file '%s': %s", path, strerror(errno));
    return SPR_ERR_IO;
  }
  // relative file names are beside the terrain file: its directory, of any length
  const char* slash = strrchr(path, '/');
  const size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
  char *line = NULL, *full = NULL, msg[768];
  size_t cap = 0;
  long ln = 0;
  int nel = 0, r;
  sprStatus st = SPR_OK;
  while (st == SPR_OK && (r = terrain_line(f, &line, &cap)) != 0) {
    ln++;
    if (r < 0) {
      if (r == -1)
        spr__err(err, errsz, "%s:%ld: out of memory", path, ln);
      else if (r == -2)
        spr__err(err, errsz, "%s:%ld: line longer than %d bytes (a terrain line is one element)", path, ln,
                 SPR__TERRAIN_LINE_MAX - 1);
      else
        spr__err(err, errsz, "%s:%ld: contains a NUL byte (not a text file)", path, ln);
      st = r == -1 ? SPR_ERR_NOMEM : SPR_ERR_INVALID;
      break;
    }
    char* hash = strchr(line, '#');
    if (hash) *hash = 0;
    char* save = NULL;
    char* tok = strtok_r(line, " \t", &save);
    if (!tok) continue;
    if (!strcmp(tok, "none")) {
      if ((tok = strtok_r(NULL, " \t", &save))) {
        spr__err(err, errsz, "%s:%ld: 'none' (no ground plane) takes no keys, got '%.80s'", path, ln, tok);
        st = SPR_ERR_INVALID;
        break;
      }
      spr_spec_set_ground_plane(s, 0);
      nel++;
      continue;
    }
    sprGeomDef g = spr_geom_def_default();
    if (spr_terrain_def_set(&g, "type", tok, msg, sizeof msg) != SPR_OK) {
      spr__err(err, errsz, "%s:%ld: %s", path, ln, msg);
      st = SPR_ERR_INVALID;
      break;
    }
    while (st == SPR_OK && (tok = strtok_r(NULL, " \t", &save))) {
      char* eq = strchr(tok, '=');
      if (!eq) {
        spr__err(err, errsz, "%s:%ld: '%.80s' must be KEY=VALUE", path, ln, tok);
        st = SPR_ERR_INVALID;
        break;
      }
      *eq = 0;
      const size_t vlen = strlen(eq + 1);
      if (vlen > SPR__TERRAIN_VALUE_MAX) {
        spr__err(err, errsz, "%s:%ld: parameter '%.80s': value of %zu bytes, longer than the %d allowed", path, ln, tok,
                 vlen, SPR__TERRAIN_VALUE_MAX);
        st = SPR_ERR_INVALID;
        break;
      }
      const sprStatus k = spr_terrain_def_set(&g, tok, eq + 1, msg, sizeof msg);
      if (k != SPR_OK) {
        spr__err(err, errsz, "%s:%ld: %s", path, ln, msg);
        st = k;
      }
    }
    if (st != SPR_OK) break;
    if (g.file && g.file[0] != '/' && dirlen) {
      free(full);
      if (!(full = malloc(dirlen + strlen(g.file) + 1))) {
        spr__err(err, errsz, "%s:%ld: out of memory", path, ln);
        st = SPR_ERR_NOMEM;
        break;
      }
      memcpy(full, path, dirlen);
      strcpy(full + dirlen, g.file);
      g.file = full;
    }
    if (spr_spec_add_terrain(s, &g) == SPR_NONE) {
      snprintf(msg, sizeof msg, "%s", spr_spec_error(s)); // the spec's message is the buffer written next
      spr__err(err, errsz, "%s:%ld: %s", path, ln, msg);
      st = SPR_ERR_INVALID;
      break;
    }
    nel++;
  }
  if (st == SPR_OK && ferror(f)) {
    spr__err(err, errsz, "terrain file '%s': read error", path);
    st = SPR_ERR_IO;
  }
  if (st == SPR_OK && nel == 0) {
    spr__err(err, errsz, "terrain file '%s' has no elements", path);
    st = SPR_ERR_INVALID;
  }
  free(line);
  free(full);
  fclose(f);
  return st;
}
