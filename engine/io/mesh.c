/* sprung — engine/io/mesh.c: triangle meshes through assimp, and exact polyhedral mass
 * properties (divergence theorem over signed tetrahedra, as Mirtich 1996 / Tonon 2004).
 * SPDX-License-Identifier: MIT */
#define _GNU_SOURCE // qsort_r
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "sprung/mesh.h"

void spr_mesh_free(sprMesh* mesh) {
  if (!mesh) return;
  free(mesh->vert);
  free(mesh->tri);
  memset(mesh, 0, sizeof *mesh);
}

// ---------------------------------------------------------------- loading

typedef struct {
  sprMesh* m;
  int capv, capt;
  double scale[3];
  int nomem;
} Gather;

static int grow(void** p, int* cap, int need, size_t elem) {
  if (need <= *cap) return 1;
  int c = *cap ? *cap : 64;
  while (c < need) c *= 2;
  void* q = realloc(*p, (size_t)c * elem);
  if (!q) return 0;
  *p = q;
  *cap = c;
  return 1;
}

// world = parent * node transform (assimp matrices are row-major, column vectors)
static void gather_node(Gather* g, const struct aiScene* sc, const struct aiNode* nd, const double parent[12]) {
  const struct aiMatrix4x4* t = &nd->mTransformation;
  const double l[12] = {t->a1, t->a2, t->a3, t->a4, t->b1, t->b2, t->b3, t->b4, t->c1, t->c2, t->c3, t->c4};
  double w[12];
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 4; c++)
      w[4 * r + c] = parent[4 * r] * l[c] + parent[4 * r + 1] * l[4 + c] + parent[4 * r + 2] * l[8 + c];
    w[4 * r + 3] += parent[4 * r + 3];
  }
  // a mirroring transform (negative determinant) flips the triangles' winding
  double det =
      w[0] * (w[5] * w[10] - w[6] * w[9]) - w[1] * (w[4] * w[10] - w[6] * w[8]) + w[2] * (w[4] * w[9] - w[5] * w[8]);
  int flip = det < 0;
  for (unsigned k = 0; k < nd->mNumMeshes && !g->nomem; k++) {
    const struct aiMesh* am = sc->mMeshes[nd->mMeshes[k]];
    sprMesh* m = g->m;
    int v0 = m->nvert;
    if (!grow((void**)&m->vert, &g->capv, v0 + (int)am->mNumVertices, 3 * sizeof(double))) {
      g->nomem = 1;
      return;
    }
    for (unsigned i = 0; i < am->mNumVertices; i++) {
      const struct aiVector3D* p = &am->mVertices[i];
      for (int r = 0; r < 3; r++)
        m->vert[3 * (v0 + (int)i) + r] =
            g->scale[r] * (w[4 * r] * p->x + w[4 * r + 1] * p->y + w[4 * r + 2] * p->z + w[4 * r + 3]);
    }
    m->nvert += (int)am->mNumVertices;
    for (unsigned f = 0; f < am->mNumFaces; f++) {
      const struct aiFace* fc = &am->mFaces[f];
      if (fc->mNumIndices != 3) continue; // points and lines
      if (!grow((void**)&m->tri, &g->capt, m->ntri + 1, 3 * sizeof(int))) {
        g->nomem = 1;
        return;
      }
      int* tr = &m->tri[3 * m->ntri++];
      tr[0] = v0 + (int)fc->mIndices[0];
      tr[1] = v0 + (int)fc->mIndices[flip ? 2 : 1];
      tr[2] = v0 + (int)fc->mIndices[flip ? 1 : 2];
    }
  }
  for (unsigned k = 0; k < nd->mNumChildren && !g->nomem; k++) gather_node(g, sc, nd->mChildren[k], w);
}

// vertices in lexicographic order; the vertex array comes as qsort_r's argument (no global: two
// threads load meshes at once)
static int cmp_vert(const void* a, const void* b, void* vert) {
  const double* p = (const double*)vert + 3 * *(const int*)a;
  const double* q = (const double*)vert + 3 * *(const int*)b;
  for (int k = 0; k < 3; k++)
    if (p[k] != q[k]) return p[k] < q[k] ? -1 : 1;
  return 0;
}

// Weld vertices at exactly the same position (assimp keeps STL corners apart because their
// normals differ) and drop triangles that become degenerate, so closedness can be checked.
static int weld(sprMesh* m) {
  if (m->nvert == 0) return 1;
  int* order = malloc((size_t)m->nvert * sizeof(int));
  int* remap = malloc((size_t)m->nvert * sizeof(int));
  double* nv = malloc((size_t)m->nvert * 3 * sizeof(double));
  if (!order || !remap || !nv) {
    free(order);
    free(remap);
    free(nv);
    return 0;
  }
  for (int i = 0; i < m->nvert; i++) order[i] = i;
  qsort_r(order, (size_t)m->nvert, sizeof(int), cmp_vert, m->vert);
  int n = 0;
  for (int i = 0; i < m->nvert; i++) {
    const double* p = m->vert + 3 * order[i];
    if (n == 0 || memcmp(nv + 3 * (n - 1), p, 3 * sizeof(double)) != 0) {
      memcpy(nv + 3 * n, p, 3 * sizeof(double));
      n++;
    }
    remap[order[i]] = n - 1;
  }
  int nt = 0;
  for (int t = 0; t < m->ntri; t++) {
    int a = remap[m->tri[3 * t]], b = remap[m->tri[3 * t + 1]], c = remap[m->tri[3 * t + 2]];
    if (a == b || b == c || a == c) continue;
    m->tri[3 * nt] = a;
    m->tri[3 * nt + 1] = b;
    m->tri[3 * nt + 2] = c;
    nt++;
  }
  free(m->vert);
  m->vert = nv;
  m->nvert = n;
  m->ntri = nt;
  free(order);
  free(remap);
  return 1;
}

sprStatus spr_mesh_load(const char* path, const double scale[3], sprMesh* out, char* err, size_t errsz) {
  if (!out) {
    spr__err(err, errsz, "spr_mesh_load: out is NULL");
    return SPR_ERR_INVALID;
  }
  memset(out, 0, sizeof *out);
  if (!path) {
    spr__err(err, errsz, "spr_mesh_load: no path");
    return SPR_ERR_INVALID;
  }
  FILE* f = fopen(path, "rb");
  if (!f) {
    spr__err(err, errsz, "cannot open mesh '%s': %s", path, strerror(errno));
    return SPR_ERR_IO;
  }
  fclose(f);
  double s[3] = {1, 1, 1};
  if (scale) {
    for (int k = 0; k < 3; k++) {
      if (!isfinite(scale[k]) || scale[k] == 0) {
        spr__err(err, errsz, "mesh '%s': scale %g %g %g must be finite and nonzero", path, scale[0], scale[1],
                 scale[2]);
        return SPR_ERR_INVALID;
      }
      s[k] = scale[k];
    }
  }
  // URDF meshes are in the link frame: a COLLADA file's <up_axis> must not rotate them
  // (ROS tools read them the same way); its <unit> still scales them to metres.
  struct aiPropertyStore* props = aiCreatePropertyStore();
  if (!props) {
    spr__err(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  const struct aiScene* sc = aiImportFileExWithProperties(
      // ValidateDataStructure first: a face index out of range (a PLY can claim any) is then an
      // error here, not a read past an array inside assimp's later steps
      path, aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, NULL, props);
  aiReleasePropertyStore(props);
  if (!sc || !sc->mRootNode) {
    spr__err(err, errsz, "mesh '%s' cannot be read: %s", path, aiGetErrorString());
    if (sc) aiReleaseImport(sc);
    return SPR_ERR_INVALID;
  }
  Gather g;
  memset(&g, 0, sizeof g);
  g.m = out;
  memcpy(g.scale, s, sizeof s);
  const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  gather_node(&g, sc, sc->mRootNode, id);
  aiReleaseImport(sc);
  // a mirroring scale flips the winding too
  if (!g.nomem && s[0] * s[1] * s[2] < 0)
    for (int t = 0; t < out->ntri; t++) {
      int x = out->tri[3 * t + 1];
      out->tri[3 * t + 1] = out->tri[3 * t + 2];
      out->tri[3 * t + 2] = x;
    }
  if (g.nomem || !weld(out)) {
    spr_mesh_free(out);
    spr__err(err, errsz, "out of memory reading mesh '%s'", path);
    return SPR_ERR_NOMEM;
  }
  if (out->ntri == 0) {
    spr_mesh_free(out);
    spr__err(err, errsz, "mesh '%s' has no triangles", path);
    return SPR_ERR_INVALID;
  }
  return SPR_OK;
}

// ---------------------------------------------------------------- mass properties

static int cmp_u64(const void* a, const void* b) {
  uint64_t x = *(const uint64_t*)a, y = *(const uint64_t*)b;
  return x < y ? -1 : x > y;
}

// every directed edge once, and its reverse once: a closed, consistently oriented 2-manifold
// (edge-wise; a pinched vertex still passes, which does not change the integrals)
static int check_closed(const sprMesh* m, char* err, size_t errsz) {
  size_t ne = 3 * (size_t)m->ntri;
  uint64_t* e = malloc(ne * sizeof *e);
  if (!e) {
    spr__err(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  for (int t = 0; t < m->ntri; t++)
    for (int k = 0; k < 3; k++) {
      uint32_t a = (uint32_t)m->tri[3 * t + k], b = (uint32_t)m->tri[3 * t + (k + 1) % 3];
      e[3 * (size_t)t + (size_t)k] = ((uint64_t)a << 32) | b;
    }
  qsort(e, ne, sizeof *e, cmp_u64);
  int bad = 0;
  uint32_t ba = 0, bb = 0;
  for (size_t i = 0; i < ne && !bad; i++) {
    if (i + 1 < ne && e[i + 1] == e[i]) {
      bad = 1; // the same directed edge twice: inconsistent orientation or non-manifold
    } else {
      uint64_t rev = ((e[i] & 0xffffffffu) << 32) | (e[i] >> 32);
      if (!bsearch(&rev, e, ne, sizeof *e, cmp_u64)) bad = 2; // a boundary edge: a hole
    }
    if (bad) {
      ba = (uint32_t)(e[i] >> 32);
      bb = (uint32_t)(e[i] & 0xffffffffu);
    }
  }
  free(e);
  if (bad == 1)
    spr__err(err, errsz,
             "mesh is not consistently oriented: edge %u-%u is used twice in the same direction "
             "(flip the inward-facing triangles, or give the link an <inertial>)",
             ba, bb);
  else if (bad == 2)
    spr__err(err, errsz,
             "mesh is not closed: edge %u-%u borders one triangle only "
             "(close the mesh, or give the link an <inertial>)",
             ba, bb);
  return bad ? SPR_ERR_INVALID : SPR_OK;
}

sprStatus spr_mesh_mass_properties(const sprMesh* mesh, double density, double* mass, double com[3], double inertia[9],
                                   char* err, size_t errsz) {
  if (!mesh || !mesh->vert || !mesh->tri || mesh->ntri < 4 || mesh->nvert < 4) {
    spr__err(err, errsz, "mass properties need a closed mesh (at least 4 triangles)");
    return SPR_ERR_INVALID;
  }
  if (!isfinite(density) || density <= 0) {
    spr__err(err, errsz, "density %g kg/m^3 must be positive and finite", density);
    return SPR_ERR_INVALID;
  }
  for (int t = 0; t < 3 * mesh->ntri; t++)
    if (mesh->tri[t] < 0 || mesh->tri[t] >= mesh->nvert) {
      spr__err(err, errsz, "triangle %d names vertex %d of %d", t / 3, mesh->tri[t], mesh->nvert);
      return SPR_ERR_INVALID;
    }
  sprStatus st = check_closed(mesh, err, errsz);
  if (st != SPR_OK) return st;
  // integrate about a point near the mesh (the vertex mean) to avoid cancellation far from it
  double o[3] = {0, 0, 0};
  for (int i = 0; i < mesh->nvert; i++)
    for (int k = 0; k < 3; k++) o[k] += mesh->vert[3 * i + k] / mesh->nvert;
  // each triangle (a, b, c) with the origin spans a signed tetrahedron of volume det/6; its
  // first moment is det/24 (a + b + c); its second moment int x_i x_j = det/120 (sum_v v_i v_j + s_i s_j)
  double vol = 0, mom[3] = {0, 0, 0}, cov[9] = {0};
  for (int t = 0; t < mesh->ntri; t++) {
    double p[3][3];
    for (int v = 0; v < 3; v++)
      for (int k = 0; k < 3; k++) p[v][k] = mesh->vert[3 * mesh->tri[3 * t + v] + k] - o[k];
    double det = p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) - p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                 p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    double s[3];
    for (int k = 0; k < 3; k++) s[k] = p[0][k] + p[1][k] + p[2][k];
    vol += det / 6;
    for (int k = 0; k < 3; k++) mom[k] += det / 24 * s[k];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        cov[3 * i + j] += det / 120 * (p[0][i] * p[0][j] + p[1][i] * p[1][j] + p[2][i] * p[2][j] + s[i] * s[j]);
  }
  if (!(vol > 0)) {
    spr__err(err, errsz,
             "mesh encloses volume %g m^3: its triangles face inwards or it is flat "
             "(orient them counter-clockwise seen from outside, or give the link an <inertial>)",
             vol);
    return SPR_ERR_INVALID;
  }
  double c[3] = {mom[0] / vol, mom[1] / vol, mom[2] / vol};
  double m = density * vol;
  // covariance about the com, then I = tr(C) 1 - C
  double cc[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) cc[3 * i + j] = density * cov[3 * i + j] - m * c[i] * c[j];
  double tr = cc[0] + cc[4] + cc[8];
  if (mass) *mass = m;
  if (com)
    for (int k = 0; k < 3; k++) com[k] = c[k] + o[k];
  if (inertia)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) inertia[3 * i + j] = (i == j ? tr : 0) - cc[3 * i + j];
  return SPR_OK;
}
