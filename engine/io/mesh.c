/* sprung — engine/io/mesh.c: triangle meshes through assimp, and exact polyhedral mass
 * properties (divergence theorem over signed tetrahedra, as Mirtich 1996 / Tonon 2004).
 * SPDX-License-Identifier: MIT */
#define _GNU_SOURCE // qsort_r
#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "internal.h"
#include "mesh_scan.h"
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

// world = parent * local (assimp matrices are row-major, column vectors)
static void node_world(const struct aiNode* nd, const double parent[12], double w[12]) {
  const struct aiMatrix4x4* t = &nd->mTransformation;
  const double l[12] = {t->a1, t->a2, t->a3, t->a4, t->b1, t->b2, t->b3, t->b4, t->c1, t->c2, t->c3, t->c4};
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 4; c++)
      w[4 * r + c] = parent[4 * r] * l[c] + parent[4 * r + 1] * l[4 + c] + parent[4 * r + 2] * l[8 + c];
    w[4 * r + 3] += parent[4 * r + 3];
  }
}

// one node's meshes, placed by its world transform w; 0, or -1 out of memory, -2 too many vertices
static int gather_meshes(Gather* g, const struct aiScene* sc, const struct aiNode* nd, const double w[12]) {
  // a mirroring transform (negative determinant) flips the triangles' winding
  double det =
      w[0] * (w[5] * w[10] - w[6] * w[9]) - w[1] * (w[4] * w[10] - w[6] * w[8]) + w[2] * (w[4] * w[9] - w[5] * w[8]);
  int flip = det < 0;
  for (unsigned k = 0; k < nd->mNumMeshes; k++) {
    if (nd->mMeshes[k] >= sc->mNumMeshes) continue; // ValidateDataStructure refuses it; never read past
    const struct aiMesh* am = sc->mMeshes[nd->mMeshes[k]];
    sprMesh* m = g->m;
    int v0 = m->nvert;
    // sprMesh counts are int: a scene that adds up to more is refused, not wrapped
    if (am->mNumVertices > (unsigned)(INT_MAX / 3 - v0) || am->mNumFaces > (unsigned)(INT_MAX / 3 - m->ntri)) return -2;
    if (!grow((void**)&m->vert, &g->capv, v0 + (int)am->mNumVertices, 3 * sizeof(double))) return -1;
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
      if (!grow((void**)&m->tri, &g->capt, m->ntri + 1, 3 * sizeof(int))) return -1;
      int* tr = &m->tri[3 * m->ntri++];
      tr[0] = v0 + (int)fc->mIndices[0];
      tr[1] = v0 + (int)fc->mIndices[flip ? 2 : 1];
      tr[2] = v0 + (int)fc->mIndices[flip ? 1 : 2];
    }
  }
  return 0;
}

// The node tree in pre-order (the order the meshes had with the recursive walk), with a stack on
// the heap: a deep tree costs memory, never the thread's stack.
typedef struct {
  const struct aiNode* nd;
  double w[12]; // its world transform
} WalkItem;

static int gather_tree(Gather* g, const struct aiScene* sc) {
  int cap = 64, n = 1, rc = 0;
  WalkItem* st = malloc((size_t)cap * sizeof *st);
  if (!st) return -1;
  const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  st[0].nd = sc->mRootNode;
  node_world(sc->mRootNode, id, st[0].w);
  while (n && !rc) {
    WalkItem it = st[--n];
    rc = gather_meshes(g, sc, it.nd, it.w);
    if (rc) break;
    if (it.nd->mNumChildren > (unsigned)(INT_MAX / 2 - n)) {
      rc = -1;
      break;
    }
    if (n + (int)it.nd->mNumChildren > cap) {
      int c = cap;
      while (c < n + (int)it.nd->mNumChildren) c *= 2;
      WalkItem* q = realloc(st, (size_t)c * sizeof *st);
      if (!q) {
        rc = -1;
        break;
      }
      st = q;
      cap = c;
    }
    for (unsigned k = it.nd->mNumChildren; k-- > 0;) { // reversed: the first child is walked first
      if (!it.nd->mChildren[k]) continue;
      st[n].nd = it.nd->mChildren[k];
      node_world(st[n].nd, it.w, st[n].w);
      n++;
    }
  }
  free(st);
  return rc;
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

// ---------------------------------------------------------------- confined file access
//
// Every file assimp opens for a mesh (the mesh, a glTF's .bin, an OBJ's .mtl, a COLLADA image)
// comes through these callbacks (one MeshIo per call: two threads load at once): only regular
// files, only inside the allowed folders with symbolic links resolved, read-only, each recorded
// in the spec. A refusal is kept and fails the load even where assimp would carry on without the
// file (an .mtl), so a mesh never silently reads less, or more, than it names.

typedef struct {
  char** roots; // resolved folders
  int nroots;
  sprSpec* spec;
  char refused[SPR_ERROR_SIZE]; // the first refusal
  int failed;
} MeshIo;

static const char* kind_of(mode_t m) {
  return S_ISDIR(m)    ? "a directory"
         : S_ISFIFO(m) ? "a FIFO"
         : S_ISCHR(m)  ? "a character device"
         : S_ISBLK(m)  ? "a block device"
         : S_ISSOCK(m) ? "a socket"
                       : "not a regular file";
}

static int inside(const char* real, const char* root) {
  size_t n = strlen(root);
  if (n == 1 && root[0] == '/') return 1;
  return strncmp(real, root, n) == 0 && (real[n] == '/' || real[n] == 0);
}

static void list_roots(const MeshIo* io, char* out, size_t sz) {
  out[0] = 0;
  for (int i = 0; i < io->nroots; i++) {
    size_t n = strlen(out);
    if (n + 8 >= sz) break;
    snprintf(out + n, sz - n, "%s%s", i ? ", " : "", io->roots[i]);
  }
}

// a regular file inside the roots (check_roots) opened read-only: 0 and *fd; -1 refused (msg
// says why); -2 missing or unreadable (errno set)
static int open_checked(const MeshIo* io, const char* path, int check_roots, int* fd, struct stat* st, char* msg,
                        size_t msgsz) {
  char real[PATH_MAX];
  if (!realpath(path, real)) return -2;
  if (check_roots) {
    int ok = 0;
    for (int i = 0; i < io->nroots && !ok; i++) ok = inside(real, io->roots[i]);
    if (!ok) {
      char r[384];
      list_roots(io, r, sizeof r);
      spr__err(msg, msgsz, "'%s' (%s) is outside the folders a mesh may read (%s)", path, real, r);
      return -1;
    }
  }
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then tells what it is
  *fd = open(real, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (*fd < 0) return -2;
  if (fstat(*fd, st) != 0 || !S_ISREG(st->st_mode)) {
    spr__err(msg, msgsz, "'%s' is %s, not a regular file", path, kind_of(st->st_mode));
    close(*fd);
    return -1;
  }
  int fl = fcntl(*fd, F_GETFL);
  if (fl != -1) fcntl(*fd, F_SETFL, fl & ~O_NONBLOCK);
  return 0;
}

static void io_refuse(MeshIo* io, const char* msg) {
  if (!io->failed) snprintf(io->refused, sizeof io->refused, "%s", msg);
  io->failed = 1;
}

static size_t f_read(struct aiFile* f, char* buf, size_t size, size_t count) {
  return fread(buf, size, count, (FILE*)f->UserData);
}
static size_t f_write(struct aiFile* f, const char* buf, size_t size, size_t count) {
  (void)f, (void)buf, (void)size, (void)count;
  return 0;
}
static size_t f_tell(struct aiFile* f) {
  long t = ftell((FILE*)f->UserData);
  return t < 0 ? 0 : (size_t)t;
}
static size_t f_size(struct aiFile* f) {
  struct stat st;
  return fstat(fileno((FILE*)f->UserData), &st) == 0 && st.st_size > 0 ? (size_t)st.st_size : 0;
}
static enum aiReturn f_seek(struct aiFile* f, size_t off, enum aiOrigin o) {
  int wh = o == aiOrigin_SET ? SEEK_SET : o == aiOrigin_CUR ? SEEK_CUR : SEEK_END;
  if (off > LONG_MAX) return aiReturn_FAILURE;
  return fseek((FILE*)f->UserData, (long)off, wh) == 0 ? aiReturn_SUCCESS : aiReturn_FAILURE;
}
static void f_flush(struct aiFile* f) { (void)f; }

static struct aiFile* io_open(struct aiFileIO* fio, const char* path, const char* mode) {
  MeshIo* io = (MeshIo*)(void*)fio->UserData;
  char msg[SPR_ERROR_SIZE];
  if (!path || !mode || strpbrk(mode, "wa+")) {
    spr__err(msg, sizeof msg, "'%s': a mesh may only read files (mode \"%s\")", path ? path : "", mode ? mode : "");
    io_refuse(io, msg);
    return NULL;
  }
  int fd;
  struct stat st;
  int rc = open_checked(io, path, 1, &fd, &st, msg, sizeof msg);
  if (rc == -1) io_refuse(io, msg);
  if (rc) return NULL;
  FILE* f = fdopen(fd, "rb");
  struct aiFile* af = f ? calloc(1, sizeof *af) : NULL;
  if (!af || (io->spec && spr_spec_add_file(io->spec, path) != SPR_OK)) {
    io_refuse(io, "out of memory");
    if (f)
      fclose(f);
    else
      close(fd);
    free(af);
    return NULL;
  }
  af->ReadProc = f_read;
  af->WriteProc = f_write;
  af->TellProc = f_tell;
  af->FileSizeProc = f_size;
  af->SeekProc = f_seek;
  af->FlushProc = f_flush;
  af->UserData = (aiUserData)(void*)f;
  return af;
}

static void io_close(struct aiFileIO* fio, struct aiFile* af) {
  (void)fio;
  if (!af) return;
  fclose((FILE*)af->UserData);
  free(af);
}

// the pre-scan's look at a glTF buffer file: its size, confined like every open
static long long res_size(void* user, const char* path, char* err, size_t errsz) {
  int fd;
  struct stat st;
  int rc = open_checked(user, path, 1, &fd, &st, err, errsz);
  if (rc) return rc;
  close(fd);
  return (long long)st.st_size;
}

static int add_root(MeshIo* io, const char* dir) {
  char real[PATH_MAX];
  if (!dir || !dir[0] || !realpath(dir, real)) return 0; // a folder that does not exist holds nothing
  for (int i = 0; i < io->nroots; i++)
    if (!strcmp(io->roots[i], real)) return 0;
  char** r = realloc(io->roots, (size_t)(io->nroots + 1) * sizeof *r);
  if (!r) return -1;
  io->roots = r;
  if (!(io->roots[io->nroots] = spr__strdup(real))) return -1;
  io->nroots++;
  return 0;
}

static int add_dir_of(MeshIo* io, const char* file) {
  char dir[PATH_MAX];
  snprintf(dir, sizeof dir, "%s", file);
  char* sl = strrchr(dir, '/');
  if (!sl) return add_root(io, ".");
  if (sl == dir)
    sl[1] = 0;
  else
    *sl = 0;
  return add_root(io, dir);
}

// assimp's C API keeps the last error in one process-wide string, written by a failed import:
// imports and the read of that string are serialised (the checks, the walk and the weld are not)
static pthread_mutex_t g_assimp_lock = PTHREAD_MUTEX_INITIALIZER;

// bytes a mesh may make assimp allocate: a quarter of physical memory
static uint64_t mem_budget(void) {
  long pages = sysconf(_SC_PHYS_PAGES), psz = sysconf(_SC_PAGESIZE);
  uint64_t b = pages > 0 && psz > 0 ? (uint64_t)pages * (uint64_t)psz / 4 : (uint64_t)1 << 30;
  return b;
}

sprMeshOptions spr_mesh_options_default(void) {
  sprMeshOptions o;
  memset(&o, 0, sizeof o);
  return o;
}

sprStatus spr_mesh_load(const char* path, const double scale[3], sprMesh* out, char* err, size_t errsz) {
  return spr_mesh_load_opt(path, scale, NULL, out, err, errsz);
}

static sprStatus load(const char* path, const double s[3], MeshIo* io, sprMesh* out, char* err, size_t errsz) {
  char msg[SPR_ERROR_SIZE];
  int fd;
  struct stat st;
  int rc = open_checked(io, path, 0, &fd, &st, msg, sizeof msg); // the mesh itself was asked for by name
  if (rc == -2) {
    spr__err(err, errsz, "cannot open mesh '%s': %s", path, strerror(errno));
    return SPR_ERR_IO;
  }
  if (rc == -1) {
    spr__err(err, errsz, "mesh %s", msg);
    return SPR_ERR_INVALID;
  }
  // its own folder, and the real one's if it is a link (a ROS symlink install links each file)
  char real[PATH_MAX];
  if (add_dir_of(io, path) || (realpath(path, real) && add_dir_of(io, real))) {
    close(fd);
    spr__err(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  const uint64_t budget = mem_budget();
  if ((uint64_t)st.st_size > budget) {
    close(fd);
    spr__err(err, errsz,
             "mesh '%s' has %lld bytes, more than the %llu MB a mesh may use (a quarter of physical memory)", path,
             (long long)st.st_size, (unsigned long long)(budget >> 20));
    return SPR_ERR_INVALID;
  }
  // the pre-scan reads the whole file (assimp does the same next)
  size_t len = (size_t)st.st_size;
  unsigned char* buf = malloc(len + 1);
  size_t got = 0;
  while (buf && got < len) {
    ssize_t r = read(fd, buf + got, len - got);
    if (r <= 0) break;
    got += (size_t)r;
  }
  close(fd);
  if (!buf) {
    spr__err(err, errsz, "out of memory reading mesh '%s'", path);
    return SPR_ERR_NOMEM;
  }
  if (got != len) {
    free(buf);
    spr__err(err, errsz, "cannot read mesh '%s': %s", path, strerror(errno));
    return SPR_ERR_IO;
  }
  sprMeshScan scan = {path, buf, len, budget, res_size, io};
  rc = spr__mesh_scan(&scan, err, errsz);
  free(buf);
  if (rc) return SPR_ERR_INVALID;
  // URDF meshes are in the link frame: a COLLADA file's <up_axis> must not rotate them
  // (ROS tools read them the same way); its <unit> still scales them to metres.
  struct aiPropertyStore* props = aiCreatePropertyStore();
  if (!props) {
    spr__err(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  struct aiFileIO fio = {io_open, io_close, (aiUserData)(void*)io};
  pthread_mutex_lock(&g_assimp_lock);
  // ValidateDataStructure first: a face index out of range (a PLY can claim any) is then an
  // error here, not a read past an array inside assimp's later steps. The other steps run only
  // once every face has a vertex: assimp 5.2's triangulation aborts the process (an assertion)
  // on a face with none, which a PLY or OFF file can state.
  msg[0] = 0;
  const struct aiScene* sc = aiImportFileExWithProperties(path, aiProcess_ValidateDataStructure, &fio, props);
  if (!sc || !sc->mRootNode) snprintf(msg, sizeof msg, "%s", aiGetErrorString());
  for (unsigned k = 0; sc && sc->mRootNode && !msg[0] && k < sc->mNumMeshes; k++)
    for (unsigned f = 0; f < sc->mMeshes[k]->mNumFaces; f++)
      if (sc->mMeshes[k]->mFaces[f].mNumIndices == 0) {
        snprintf(msg, sizeof msg, "face %u of mesh %u has no vertices", f, k);
        break;
      }
  if (sc && sc->mRootNode && !msg[0]) {
    const struct aiScene* pp = aiApplyPostProcessing(sc, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!pp) {
      snprintf(msg, sizeof msg, "%s", aiGetErrorString());
      sc = NULL; // assimp frees the scene when a post-processing step fails
    }
  }
  if (msg[0] && sc && sc->mRootNode) {
    aiReleaseImport(sc);
    sc = NULL;
  }
  pthread_mutex_unlock(&g_assimp_lock);
  aiReleasePropertyStore(props);
  if (io->failed || !sc || !sc->mRootNode) {
    if (io->failed)
      spr__err(err, errsz, "mesh '%s' refused: %s", path, io->refused);
    else
      spr__err(err, errsz, "mesh '%s' cannot be read: %s", path, msg);
    if (sc) aiReleaseImport(sc);
    return SPR_ERR_INVALID;
  }
  Gather g;
  memset(&g, 0, sizeof g);
  g.m = out;
  memcpy(g.scale, s, 3 * sizeof *s);
  rc = gather_tree(&g, sc);
  aiReleaseImport(sc);
  if (rc == -2) {
    spr_mesh_free(out);
    spr__err(err, errsz, "mesh '%s' has more vertices or triangles than a mesh may hold (%d)", path, INT_MAX / 3);
    return SPR_ERR_INVALID;
  }
  // a mirroring scale flips the winding too
  if (!rc && s[0] * s[1] * s[2] < 0)
    for (int t = 0; t < out->ntri; t++) {
      int x = out->tri[3 * t + 1];
      out->tri[3 * t + 1] = out->tri[3 * t + 2];
      out->tri[3 * t + 2] = x;
    }
  if (rc || !weld(out)) {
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

sprStatus spr_mesh_load_opt(const char* path, const double scale[3], const sprMeshOptions* opt, sprMesh* out, char* err,
                            size_t errsz) {
  if (!out) {
    spr__err(err, errsz, "spr_mesh_load: out is NULL");
    return SPR_ERR_INVALID;
  }
  memset(out, 0, sizeof *out);
  if (!path || !path[0]) {
    spr__err(err, errsz, "spr_mesh_load: no path");
    return SPR_ERR_INVALID;
  }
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
  MeshIo io;
  memset(&io, 0, sizeof io);
  sprMeshOptions o = opt ? *opt : spr_mesh_options_default();
  io.spec = o.spec;
  sprStatus st = SPR_OK;
  for (int i = 0; i < o.nroots && o.roots && st == SPR_OK; i++)
    if (add_root(&io, o.roots[i])) st = SPR_ERR_NOMEM;
  if (st != SPR_OK)
    spr__err(err, errsz, "out of memory");
  else
    st = load(path, s, &io, out, err, errsz);
  for (int i = 0; i < io.nroots; i++) free(io.roots[i]);
  free(io.roots);
  return st;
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
