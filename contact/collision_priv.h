/* sprung — contact/collision_priv.h: the geometry module's private structures (contact/collision.c,
 * contact/terrain.c). The spec, model and data each reach them through one pointer. */
#ifndef SPRUNG_GEOM_PRIV_H
#define SPRUNG_GEOM_PRIV_H

#include "contact_priv.h"
#include "sprung/geom.h"

// spec side: owned copies of the definitions (names, files, vertex, index and height arrays)
struct sprGeomSpec {
  int ngeom, cap_geom;
  sprGeomDef* geom; // link geoms
  int nterr, cap_terr;
  sprGeomDef* terr; // terrain elements
  int ncoll, cap_coll;
  sprGeomDef* coll; // URDF <collision> shapes, used on request
  int npair, cap_pair;
  int* pair; // self-collision body pairs (2 per pair, spec body ids)
  int no_ground_plane;
  sprGeomOptions opt;
};

// one collidable thing on the robot: a link geom, or a point/sphere contact element
enum { GI_GEOM = 0, GI_SPHERE_ELEMENT = 1, GI_POINT_ELEMENT = 2 };
typedef struct GeomItem {
  int kind, index, body;
  sprShape shape;
  double pos[3], R[9]; // in the body frame
  double size[3];
  int nvert, ntri;
  double* vert; // owned (meshes)
  int* tri;
  const sprContactParams* params;
  const char* name; // owned
} GeomItem;

typedef struct Terrain {
  sprShape shape;
  double pos[3], R[9]; // world
  double size[3], normal[3], height;
  int nvert, ntri;
  double* vert; // owned
  int* tri;
  int nx, ny;
  double dx, dy;
  double* hf;       // heights in ODE's row order (owned)
  const char* name; // owned
  // meshes, for merging what coplanar triangles report (collision.c, merge_mesh_pair): per
  // triangle its world plane (unit normal, offset) and world vertices, and per edge (k: vertex k
  // to k + 1) the triangle across it and whether that one lies in the same plane (owned)
  double* tplane;       // (4 ntri) nx ny nz h: {p : n.p = h}
  double* twv;          // (9 ntri) world vertices
  unsigned char* tflat; // (3 ntri)
  int* tnbr;            // (3 ntri) the triangle across each edge, or -1
} Terrain;

struct sprGeomModel {
  int nitem, ngeom; // items: the ngeom link geoms first, then the contact elements
  GeomItem* item;
  int nterr;
  Terrain* terr;
  int npair;
  int* pair; // model body ids
  sprGeomOptions opt;
  int capacity;
  int has_mesh;       // ODE's trimesh colliders share one cache unless it is thread-local
  double up[3];       // against gravity: the direction point rays are cast from
  double item_radius; // the largest robot item's bounding radius, m (sizes the height-field warm-up)
};

// Limits on what a file or a definition may hold (the rule: docs/guide/contact-and-terrain.md,
// "Limits"). ODE asserts (aborts) or throws on values far outside them: its height-field
// collider turns coordinates / dx into int cell indices, and its colliders' working buffers
// grow with the cells a geom covers.
#define SPR__LEN_MAX 1e4                // m: any size, position, height, mesh coordinate (10 km)
#define SPR__LEN_MIN 1e-6               // m: the smallest side, radius or length of a terrain element (1 um)
#define SPR__HF_DX_MIN 1e-4             // m: the finest height-field spacing (0.1 mm)
#define SPR__HF_CELLS_MAX (1L << 24)    // height-field samples, at most (4096 x 4096)
#define SPR__HF_CELL_BYTES 32           // bytes a sample costs at its peak (CSV parse and copies)
#define SPR__HF_ZONE_MAX 4096           // samples a robot geom may cover on a height field at once (64 x 64)
#define SPR__WORLD_MAX 1e6              // m: a robot geom farther from the origin means the state diverged
#define SPR__TERRAIN_LINE_MAX (1 << 20) // bytes of a terrain-file line, with its end
#define SPR__TERRAIN_VALUE_MAX 4095     // bytes of one value (a file name: PATH_MAX - 1)

// the height-field sample limit on this machine: SPR__HF_CELLS_MAX or what half its memory holds
// at SPR__HF_CELL_BYTES a sample, the smaller; *mem_gb (may be NULL) the memory, GB
long spr__hf_cell_limit(double* mem_gb);
// terrain.c: read a height-field CSV (rows along y, columns along x); NaN, empty cells and ragged
// rows are errors naming the file, line and column. *h is malloc'ed (ny x nx).
int spr__hfield_read_csv(const char* path, double** h, int* nx, int* ny, char* err, size_t errsz);
// check a triangle mesh: indices in range, finite vertices, no degenerate triangle, every edge
// shared by at most two triangles with opposite orientation (manifold, consistently wound)
int spr__mesh_check(const char* what, int nvert, const double* vert, int ntri, const int* tri, char* err, size_t errsz);
// load a mesh file through the mesh loader into malloc'ed arrays; the files it reads are recorded
// in s (NULL: not recorded)
int spr__mesh_file(sprSpec* s, const char* path, const double* scale, int* nvert, double** vert, int* ntri, int** tri,
                   char* err, size_t errsz);

#endif
