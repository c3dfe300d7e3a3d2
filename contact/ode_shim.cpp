// sprung — contact/ode_shim.cpp: every ODE call that can allocate, behind a try/catch.
//
// ODE is C++: its height-field collider grows its working buffers with new[], OPCODE builds its
// trees with new, and its geoms come from dAlloc. An exception (std::bad_alloc when the machine
// or an rlimit runs out) must not unwind into sprung's C code, so collision.c makes those calls
// only through the functions here, which turn an exception into a NULL or -1 return. dAlloc and
// dRealloc are routed to handlers that throw instead of returning NULL, which ODE's constructors
// would write through. After an exception ODE may have left a collider's buffer pointers
// dangling (its reset-then-allocate pattern), so the caller must stop using that data's ODE
// objects (collision.c: sprGeomData.broken).

#include <cstdlib>
#include <new>

#include <ode/ode.h>

#include "ode_shim.h"

namespace {

void* alloc_or_throw(dsizeint n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}

void* realloc_or_throw(void* p, dsizeint, dsizeint n) {
  void* q = std::realloc(p, n ? n : 1);
  if (!q) throw std::bad_alloc();
  return q;
}

void free_plain(void* p, dsizeint) { std::free(p); }

} // namespace

extern "C" int spr__ode_init(void) {
  try {
    dSetAllocHandler(alloc_or_throw);
    dSetReallocHandler(realloc_or_throw);
    dSetFreeHandler(free_plain);
    return dInitODE2(0) != 0 ? 0 : -1;
  } catch (...) { return -1; }
}

extern "C" int spr__ode_thread_init(void) {
  try {
    return dAllocateODEDataForThread(dAllocateMaskAll) != 0 ? 0 : -1;
  } catch (...) { return -1; }
}

extern "C" dGeomID spr__ode_geom(sprOdeKind kind, const double* a) {
  try {
    switch (kind) {
      case SPR_ODE_SPHERE: return dCreateSphere(NULL, a[0]);
      case SPR_ODE_BOX: return dCreateBox(NULL, a[0], a[1], a[2]);
      case SPR_ODE_CAPSULE: return dCreateCapsule(NULL, a[0], a[1]);
      case SPR_ODE_CYLINDER: return dCreateCylinder(NULL, a[0], a[1]);
      case SPR_ODE_RAY: return dCreateRay(NULL, a[0]);
      case SPR_ODE_PLANE: return dCreatePlane(NULL, a[0], a[1], a[2], a[3]);
    }
  } catch (...) {}
  return NULL;
}

extern "C" dGeomID spr__ode_trimesh(dTriMeshDataID* td, int nv, const double* v, int nt, const int* t) {
  *td = NULL;
  try {
    *td = dGeomTriMeshDataCreate();
    if (!*td) return NULL;
    dGeomTriMeshDataBuildDouble(*td, v, 3 * sizeof(double), nv, t, 3 * nt, 3 * sizeof(int));
    return dCreateTriMesh(NULL, *td, NULL, NULL, NULL);
  } catch (...) {
    return NULL; // *td (if made) is destroyed by the caller
  }
}

extern "C" dGeomID spr__ode_trimesh_geom(dTriMeshDataID td) {
  try {
    return td ? dCreateTriMesh(NULL, td, NULL, NULL, NULL) : NULL;
  } catch (...) { return NULL; }
}

extern "C" dHeightfieldDataID spr__ode_hfield_data(const double* h, double width, double depth, int nx, int ny,
                                                   double lo, double hi) {
  dHeightfieldDataID d = NULL;
  try {
    d = dGeomHeightfieldDataCreate();
    if (!d) return NULL;
    dGeomHeightfieldDataBuildDouble(d, h, 0, width, depth, nx, ny, 1.0, 0.0, 1.0, 0); // h not copied
    dGeomHeightfieldDataSetBounds(d, lo, hi);
    return d;
  } catch (...) {
    if (d) dGeomHeightfieldDataDestroy(d);
    return NULL;
  }
}

extern "C" dGeomID spr__ode_hfield(dHeightfieldDataID d) {
  try {
    return dCreateHeightfield(NULL, d, 1);
  } catch (...) { return NULL; }
}

extern "C" dSpaceID spr__ode_simple_space(void) {
  try {
    return dSimpleSpaceCreate(NULL);
  } catch (...) { return NULL; }
}

extern "C" int spr__ode_collide(dGeomID a, dGeomID b, int n, dContactGeom* c, int skip) {
  try {
    return dCollide(a, b, n, c, skip);
  } catch (...) { return -1; }
}

extern "C" int spr__ode_space_collide(dSpaceID space, void* data, dNearCallback* cb) {
  try {
    dSpaceCollide(space, data, cb);
    return 0;
  } catch (...) { return -1; }
}
