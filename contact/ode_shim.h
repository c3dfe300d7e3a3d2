/* sprung — contact/ode_shim.h: the ODE calls that can allocate, wrapped so that no C++
 * exception reaches C (contact/ode_shim.cpp). Each returns NULL or -1 where ODE threw; the
 * caller then reports "out of memory" and stops using that data's ODE objects. */
#ifndef SPRUNG_ODE_SHIM_H
#define SPRUNG_ODE_SHIM_H

#include <ode/ode.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sprOdeKind {
  SPR_ODE_SPHERE,   // a[0] radius
  SPR_ODE_BOX,      // a[0..2] sides
  SPR_ODE_CAPSULE,  // a[0] radius, a[1] length
  SPR_ODE_CYLINDER, // a[0] radius, a[1] length
  SPR_ODE_RAY,      // a[0] length
  SPR_ODE_PLANE     // a[0..3] normal, offset
} sprOdeKind;

// dInitODE2, with dAlloc/dRealloc handlers that throw (caught here and below) instead of
// returning NULL; 0 or -1
int spr__ode_init(void);
// this thread's collider caches (dAllocateODEDataForThread); 0 or -1
int spr__ode_thread_init(void);
dGeomID spr__ode_geom(sprOdeKind kind, const double* a);
// a trimesh from (nv x 3) vertices and (nt x 3) indices, which must outlive it; *td its data
// (to destroy, also when NULL is returned)
dGeomID spr__ode_trimesh(dTriMeshDataID* td, int nv, const double* v, int nt, const int* t);
// another trimesh geom on the same data
dGeomID spr__ode_trimesh_geom(dTriMeshDataID td);
// height-field data over (nx x ny) samples h (not copied) spanning width x depth, bounds lo..hi
dHeightfieldDataID spr__ode_hfield_data(const double* h, double width, double depth, int nx, int ny, double lo,
                                        double hi);
dGeomID spr__ode_hfield(dHeightfieldDataID d); // placeable
dSpaceID spr__ode_simple_space(void);
// dCollide; -1 where ODE threw
int spr__ode_collide(dGeomID a, dGeomID b, int n, dContactGeom* c, int skip);
// dSpaceCollide; -1 where ODE threw (cb must not throw: its own dCollide calls go through
// spr__ode_collide)
int spr__ode_space_collide(dSpaceID space, void* data, dNearCallback* cb);

#ifdef __cplusplus
}
#endif

#endif
