/* sprung — engine/place.c: spr_spec_place, the placement helper: the model's lowest contact
 * point put at a height above the ground, at rest, in its initial pose. The pose is evaluated by
 * compiling the spec once (the same kinematics every run uses), so what is lowest is found on the
 * model exactly as it will start. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"

// a point in body b's frame (m) to the world at the evaluated pose; height along the ground normal
static double height_of(const sprModel* m, sprData* d, int b, const double* local, const double* n) {
  double p[3];
  spr_point_state(m, d, b, local, p, NULL);
  return v3_dot(p, n);
}

// the lowest point of one link geom (analytic where the shape allows), along n
static double geom_lowest(const sprModel* m, sprData* d, int b, const sprGeomDef* g, const double* n) {
  double R[9], Rb[9], pb[3];
  m3_from_rpy(R, g->rpy);
  spr_body_pose(m, d, b, pb, Rb);
  double Rw[9]; // geom frame in the world
  m3_mul(Rw, Rb, R);
  double c = height_of(m, d, b, g->pos, n);
  double nl[3]; // the normal in the geom's frame: the support along -n is analytic
  m3_tmulv(nl, Rw, n);
  switch (g->shape) {
    case SPR_SHAPE_SPHERE: return c - g->size[0];
    case SPR_SHAPE_BOX:
      return c - 0.5 * (g->size[0] * fabs(nl[0]) + g->size[1] * fabs(nl[1]) + g->size[2] * fabs(nl[2]));
    case SPR_SHAPE_CAPSULE: return c - 0.5 * g->size[1] * fabs(nl[2]) - g->size[0];
    case SPR_SHAPE_CYLINDER: {
      const double rad = sqrt(fmax(0, 1 - nl[2] * nl[2]));
      return c - 0.5 * g->size[1] * fabs(nl[2]) - g->size[0] * rad;
    }
    default: break;
  }
  // a mesh: the vertices of the body's <collision> triangle sets (the geom's own are read at compile)
  double lo = INFINITY;
  for (int i = 0; i < spr_model_collision_count(m); i++) {
    int bi;
    sprMesh mesh;
    if (spr_model_collision(m, i, &bi, &mesh) != SPR_OK || bi != b) continue;
    for (int k = 0; k < mesh.nvert; k++) lo = fmin(lo, height_of(m, d, b, mesh.vert + 3 * k, n));
  }
  return lo;
}

sprStatus spr_spec_place(sprSpec* s, double height) {
  char* err = s ? s->error : NULL;
  const size_t errsz = s ? sizeof s->error : 0;
  if (!s) return spr__fail(NULL, 0, SPR_ERR_INVALID, "spr_spec_place: no spec");
  if (!isfinite(height) || height < 0) {
    spr__err(err, errsz, "placement height %g m must be finite and >= 0 (above the ground)", height);
    return SPR_ERR_INVALID;
  }
  char msg[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, msg, sizeof msg);
  sprData* d = m ? spr_data_new(m, msg, sizeof msg) : NULL;
  if (!d || spr_forward(m, d) != SPR_OK) {
    if (d) snprintf(msg, sizeof msg, "%s", d->error);
    spr__err(err, errsz, "placement: %s", msg);
    spr_data_free(d);
    spr_model_free(m);
    return SPR_ERR_INVALID;
  }
  const double* n = s->ground.normal;
  double lo = INFINITY;
  const char* what = NULL;
  for (int c = 0; c < m->ncontact; c++) {
    double z = height_of(m, d, m->con_body[c], m->con_pos + 3 * c, n) - m->con_radius[c];
    if (z < lo) lo = z, what = m->con_name[c];
  }
  for (int g = 0; g < spr_spec_geom_count(s); g++) {
    const sprGeomDef* G = spr_spec_geom(s, g);
    int b = spr_body_id(m, s->body[G->body].name);
    double z = b >= 0 ? geom_lowest(m, d, b, G, n) : INFINITY;
    if (z < lo) lo = z, what = s->body[G->body].name;
  }
  // without contact elements or geoms, the <collision> triangle sets (a model with contact none)
  for (int i = 0; !what && i < spr_model_collision_count(m); i++) {
    int b;
    sprMesh mesh;
    if (spr_model_collision(m, i, &b, &mesh) != SPR_OK) continue;
    for (int k = 0; k < mesh.nvert; k++) lo = fmin(lo, height_of(m, d, b, mesh.vert + 3 * k, n));
  }
  if (!what && isfinite(lo)) what = "a <collision> shape";
  char name[128] = ""; // what names a string of the model, which is freed next
  if (what) snprintf(name, sizeof name, "%s", what);
  spr_data_free(d);
  spr_model_free(m);
  if (!what || !isfinite(lo)) {
    spr__err(err, errsz, "placement: the model has no contact point, geom or <collision> shape to place on the ground");
    return SPR_ERR_INVALID;
  }
  const double shift = s->ground.height + height - lo; // along the ground normal
  sprRootDef r = s->root;
  switch (r.type) {
    case SPR_ROOT_FLOATING:
      for (int k = 0; k < 3; k++) r.q0[k] += shift * n[k];
      break;
    case SPR_ROOT_PLANAR_XZ:
    case SPR_ROOT_PLANAR_XZ_PITCH:
      if (fabs(n[1]) > 1e-12) {
        spr__err(err, errsz, "placement: a planar root moves in x and z, but the ground's normal has a y part");
        return SPR_ERR_INVALID;
      }
      r.q0[0] += shift * n[0];
      r.q0[1] += shift * n[2];
      break;
    case SPR_ROOT_SLIDER: {
      const double an = v3_dot(r.axis, n); // the root moves by q along its axis
      if (fabs(an) < 1e-9 * v3_norm(r.axis)) {
        spr__err(err, errsz,
                 "placement: the slider root's axis is parallel to the ground, so it cannot lift the "
                 "model");
        return SPR_ERR_INVALID;
      }
      r.q0[0] += shift / an;
      break;
    }
    case SPR_ROOT_FIXED:
      for (int k = 0; k < 3; k++) r.pos[k] += shift * n[k];
      break;
  }
  memset(r.qd0, 0, sizeof r.qd0); // at rest
  for (int j = 0; j < s->njoint; j++) s->joint[j].qd0 = 0;
  sprStatus st = spr_spec_set_root(s, &r);
  if (st == SPR_OK)
    spr__log(SPR_LOG_INFO, "placed: lowest point (%s) moved by %.6g m to %.6g m above the ground", name, shift, height);
  return st;
}
