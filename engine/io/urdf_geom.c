/* sprung — engine/io/urdf_geom.c: where a URDF's mesh files are (package:// search) and the
 * URDF primitives as triangle sets. */
#include "urdf_geom.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int exists(const char* p) { return access(p, R_OK) == 0; }

static void note(char* searched, size_t sz, const char* path) {
  size_t n = strlen(searched);
  if (n + 4 >= sz) return;
  snprintf(searched + n, sz - n, "%s%s", n ? ", " : "", path);
}

// try dir/rest; 1 if it exists
static int try_path(const char* dir, const char* rest, char* out, size_t outsz, char* searched, size_t ssz) {
  char p[4096];
  if (snprintf(p, sizeof p, "%s/%s", dir, rest) >= (int)sizeof p) return 0;
  note(searched, ssz, p);
  if (!exists(p)) return 0;
  snprintf(out, outsz, "%s", p);
  return 1;
}

// a package folder: either the entry itself is named pkg, or it holds pkg/
static int try_root(const char* root, const char* pkg, const char* rest, char* out, size_t outsz, char* searched,
                    size_t ssz) {
  size_t n = strlen(root);
  while (n > 1 && root[n - 1] == '/') n--;
  char r[4096];
  if (n == 0 || n >= sizeof r) return 0;
  memcpy(r, root, n);
  r[n] = 0;
  const char* base = strrchr(r, '/');
  base = base ? base + 1 : r;
  if (strcmp(base, pkg) == 0 && try_path(r, rest, out, outsz, searched, ssz)) return 1;
  char sub[4096];
  if (snprintf(sub, sizeof sub, "%s/%s", pkg, rest) >= (int)sizeof sub) return 0;
  return try_path(r, sub, out, outsz, searched, ssz);
}

static int try_list(const char* list, const char* pkg, const char* rest, char* out, size_t outsz, char* searched,
                    size_t ssz) {
  if (!list) return 0;
  const char* p = list;
  while (*p) {
    const char* e = strchr(p, ':');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    char dir[4096];
    if (n > 0 && n < sizeof dir) {
      memcpy(dir, p, n);
      dir[n] = 0;
      if (try_root(dir, pkg, rest, out, outsz, searched, ssz)) return 1;
    }
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

int spr__urdf_resolve(const char* uri, const char* urdf_dir, const char* package_path, char* out, size_t outsz,
                      char* searched, size_t ssz) {
  searched[0] = 0;
  if (strncmp(uri, "package://", 10) == 0) {
    const char* s = uri + 10;
    const char* slash = strchr(s, '/');
    if (!slash || slash == s) {
      note(searched, ssz, uri);
      return 0;
    }
    char pkg[256];
    size_t n = (size_t)(slash - s);
    if (n >= sizeof pkg) return 0;
    memcpy(pkg, s, n);
    pkg[n] = 0;
    const char* rest = slash + 1;
    if (try_list(package_path, pkg, rest, out, outsz, searched, ssz)) return 1;
    if (try_list(getenv("ROS_PACKAGE_PATH"), pkg, rest, out, outsz, searched, ssz)) return 1;
    // the URDF's folder and its parents (a package usually holds urdf/ and meshes/ side by side)
    char dir[4096];
    if (snprintf(dir, sizeof dir, "%s", urdf_dir && urdf_dir[0] ? urdf_dir : ".") >= (int)sizeof dir) return 0;
    for (int up = 0; up < 4; up++) {
      if (try_root(dir, pkg, rest, out, outsz, searched, ssz)) return 1;
      char* sl = strrchr(dir, '/');
      if (!sl || sl == dir) break;
      *sl = 0;
    }
    return 0;
  }
  const char* path = strncmp(uri, "file://", 7) == 0 ? uri + 7 : uri;
  if (path[0] == '/') {
    note(searched, ssz, path);
    if (!exists(path) || strlen(path) >= outsz) return 0; // a cut path could name another file
    snprintf(out, outsz, "%s", path);
    return 1;
  }
  return try_path(urdf_dir && urdf_dir[0] ? urdf_dir : ".", path, out, outsz, searched, ssz);
}

// ---------------------------------------------------------------- primitives

static int alloc_mesh(sprMesh* m, int nv, int nt) {
  memset(m, 0, sizeof *m);
  m->vert = malloc((size_t)nv * 3 * sizeof(double));
  m->tri = malloc((size_t)nt * 3 * sizeof(int));
  if (!m->vert || !m->tri) {
    spr_mesh_free(m);
    return -1;
  }
  m->nvert = nv;
  m->ntri = nt;
  return 0;
}

static void set_tri(sprMesh* m, int t, int a, int b, int c) {
  m->tri[3 * t] = a;
  m->tri[3 * t + 1] = b;
  m->tri[3 * t + 2] = c;
}

int spr__mesh_box(const double size[3], sprMesh* m) {
  if (alloc_mesh(m, 8, 12)) return -1;
  for (int i = 0; i < 8; i++)
    for (int k = 0; k < 3; k++) m->vert[3 * i + k] = (i >> (2 - k) & 1 ? 0.5 : -0.5) * size[k];
  // vertex i = (x bit 4, y bit 2, z bit 1); faces counter-clockwise seen from outside
  static const int F[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                               {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (int t = 0; t < 12; t++) set_tri(m, t, F[t][0], F[t][1], F[t][2]);
  return 0;
}

int spr__mesh_cylinder(double r, double len, int n, sprMesh* m) {
  if (alloc_mesh(m, 2 * n + 2, 4 * n)) return -1;
  for (int i = 0; i < n; i++) {
    double a = 2 * M_PI * i / n;
    for (int s = 0; s < 2; s++) {
      double* v = m->vert + 3 * (2 * i + s);
      v[0] = r * cos(a);
      v[1] = r * sin(a);
      v[2] = s ? 0.5 * len : -0.5 * len;
    }
  }
  const int bot = 2 * n, top = 2 * n + 1;
  m->vert[3 * bot] = m->vert[3 * bot + 1] = 0;
  m->vert[3 * bot + 2] = -0.5 * len;
  m->vert[3 * top] = m->vert[3 * top + 1] = 0;
  m->vert[3 * top + 2] = 0.5 * len;
  for (int i = 0, t = 0; i < n; i++) {
    int j = (i + 1) % n;
    int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    set_tri(m, t++, b0, b1, t1);
    set_tri(m, t++, b0, t1, t0);
    set_tri(m, t++, bot, b1, b0);
    set_tri(m, t++, top, t0, t1);
  }
  return 0;
}

int spr__mesh_sphere(double r, int rings, int seg, sprMesh* m) {
  // poles plus (rings - 1) latitude circles of seg vertices
  int nv = 2 + (rings - 1) * seg, nt = 2 * seg * (rings - 1);
  if (alloc_mesh(m, nv, nt)) return -1;
  m->vert[0] = m->vert[1] = 0;
  m->vert[2] = -r;
  m->vert[3] = m->vert[4] = 0;
  m->vert[5] = r;
  for (int k = 1; k < rings; k++) {
    double th = M_PI * k / rings, z = -r * cos(th), rho = r * sin(th);
    for (int i = 0; i < seg; i++) {
      double a = 2 * M_PI * i / seg, *v = m->vert + 3 * (2 + (k - 1) * seg + i);
      v[0] = rho * cos(a);
      v[1] = rho * sin(a);
      v[2] = z;
    }
  }
#define RV(k, i) (2 + ((k)-1) * seg + ((i) % seg))
  int t = 0;
  for (int i = 0; i < seg; i++) {
    set_tri(m, t++, 0, RV(1, i + 1), RV(1, i));
    set_tri(m, t++, 1, RV(rings - 1, i), RV(rings - 1, i + 1));
  }
  for (int k = 1; k < rings - 1; k++)
    for (int i = 0; i < seg; i++) {
      set_tri(m, t++, RV(k, i), RV(k, i + 1), RV(k + 1, i + 1));
      set_tri(m, t++, RV(k, i), RV(k + 1, i + 1), RV(k + 1, i));
    }
#undef RV
  return 0;
}
