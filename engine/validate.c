/* sprung — engine/validate.c: spr_compile checks the whole spec again before it reads it.
 * spr_spec_joint(), spr_spec_root() and spr_spec_contact() hand out pointers into the spec, so
 * a caller may have changed any field after spr_spec_add_* checked it: an id out of range or
 * an enum out of its list would otherwise index arrays out of bounds in compile.c. Every check
 * names the element and the parameter. O(n) in the number of elements. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"

static int finite_n(const double* v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

#define REQ(cond, ...) \
  do { \
    if (!(cond)) { \
      spr__err(err, errsz, __VA_ARGS__); \
      return -1; \
    } \
  } while (0)

// the fields of one joint definition (not its place in the tree)
int spr__check_joint(const sprJointDef* j, int nbody, char* err, size_t errsz) {
  const char* nm = j->name ? j->name : "(unnamed)";
  REQ(j->type == SPR_JOINT_REVOLUTE || j->type == SPR_JOINT_PRISMATIC || j->type == SPR_JOINT_FIXED,
      "joint '%s': unknown type %d", nm, (int)j->type);
  REQ(j->parent >= 0 && j->parent < nbody, "joint '%s': parent body %d does not exist", nm, j->parent);
  REQ(j->child >= 0 && j->child < nbody, "joint '%s': child body %d does not exist", nm, j->child);
  REQ(j->parent != j->child, "joint '%s': body %d cannot be its own parent", nm, j->child);
  struct {
    const char* key;
    double v;
  } f[] = {{"q0", j->q0},
           {"qd0", j->qd0},
           {"stiffness", j->stiffness},
           {"rest", j->rest},
           {"damping", j->damping},
           {"armature", j->armature},
           {"limit_stiffness", j->limit_stiffness},
           {"limit_damping", j->limit_damping},
           {"lower", j->lower},
           {"upper", j->upper}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) // limits may be infinite (one-sided), never NaN
    REQ(i < 8 ? isfinite(f[i].v) : !isnan(f[i].v), "joint '%s': %s is not finite (%g)", nm, f[i].key, f[i].v);
  REQ(finite_n(j->pos, 3) && finite_n(j->rpy, 3) && finite_n(j->axis, 3), "joint '%s': origin or axis is not finite",
      nm);
  REQ(j->type == SPR_JOINT_FIXED || v3_norm(j->axis) >= 1e-12, "joint '%s': axis is zero", nm);
  REQ(!j->limited || j->lower <= j->upper, "joint '%s': lower limit %g is above upper limit %g", nm, j->lower,
      j->upper);
  for (size_t i = 2; i < 8; i++) {
    if (i == 3) continue; // rest may be any position
    REQ(f[i].v >= 0, "joint '%s': %s must be >= 0 (got %g)", nm, f[i].key, f[i].v);
  }
  return 0;
}

int spr__check_root(const sprRootDef* r, char* err, size_t errsz) {
  const char* nm = r->name ? r->name : "root";
  REQ(r->type >= SPR_ROOT_FIXED && r->type <= SPR_ROOT_FLOATING, "root joint '%s': unknown type %d", nm, (int)r->type);
  REQ(finite_n(r->pos, 3) && finite_n(r->rpy, 3) && finite_n(r->axis, 3) && finite_n(r->q0, 7) && finite_n(r->qd0, 6),
      "root joint '%s': non-finite value", nm);
  REQ(r->type != SPR_ROOT_SLIDER || v3_norm(r->axis) >= 1e-12, "root joint '%s': slider axis is zero", nm);
  if (r->type == SPR_ROOT_FLOATING) {
    double n = sqrt(r->q0[3] * r->q0[3] + r->q0[4] * r->q0[4] + r->q0[5] * r->q0[5] + r->q0[6] * r->q0[6]);
    REQ(n >= 1e-9, "root joint '%s': initial quaternion is zero", nm);
  }
  return 0;
}

int spr__validate_spec(const sprSpec* s, char* err, size_t errsz) {
  char msg[256];
  REQ(s->nbody >= 1, "model has no bodies");
  for (int b = 0; b < s->nbody; b++) {
    REQ(s->body[b].name && s->body[b].name[0], "body %d: name is empty", b);
    if (spr__check_body(&s->body[b], msg, sizeof msg)) REQ(0, "body '%s': %s", s->body[b].name, msg);
  }
  REQ(s->root.name && s->root.name[0], "root joint: name is empty");
  if (spr__check_root(&s->root, err, errsz)) return -1;
  REQ(isfinite(s->opt.timestep) && s->opt.timestep >= 0, "time step must be positive and finite (got %g s)",
      s->opt.timestep);
  REQ(strcmp(spr_integrator_name(s->opt.integrator), "?") != 0, "unknown integrator %d (" SPR_INTEGRATORS_LIST ")",
      (int)s->opt.integrator);
  REQ(strcmp(spr_backend_name(s->opt.backend), "?") != 0, "unknown backend %d (" SPR_BACKENDS_LIST ")",
      (int)s->opt.backend);
  REQ(s->opt.rtol > 0 && isfinite(s->opt.rtol) && s->opt.atol > 0 && isfinite(s->opt.atol),
      "integrator tolerances must be positive and finite (got rtol = %g, atol = %g)", s->opt.rtol, s->opt.atol);
  REQ(finite_n(s->opt.gravity, 3), "gravity must be finite");
  int* parent_of = malloc((size_t)s->nbody * sizeof(int));
  REQ(parent_of, "out of memory");
  for (int b = 0; b < s->nbody; b++) parent_of[b] = -1;
  for (int j = 0; j < s->njoint; j++) {
    const sprJointDef* jd = &s->joint[j];
    if (!jd->name || !jd->name[0]) {
      free(parent_of);
      REQ(0, "joint %d: name is empty", j);
    }
    if (spr__check_joint(jd, s->nbody, err, errsz)) {
      free(parent_of);
      return -1;
    }
    if (parent_of[jd->child] >= 0) {
      const char* other = s->joint[parent_of[jd->child]].name;
      free(parent_of);
      REQ(0, "joint '%s': body '%s' already has parent joint '%s'", jd->name, s->body[jd->child].name, other);
    }
    parent_of[jd->child] = j;
  }
  free(parent_of);
  for (int c = 0; c < s->ncontact; c++) {
    const sprContactDef* cd = &s->contact[c];
    const char* nm = cd->name ? cd->name : "(unnamed)";
    REQ(cd->name, "contact %d: name is NULL", c);
    REQ(cd->body >= 0 && cd->body < s->nbody, "contact '%s': body %d does not exist", nm, cd->body);
    REQ(finite_n(cd->pos, 3) && isfinite(cd->radius) && cd->radius >= 0,
        "contact '%s': position must be finite and radius >= 0 (got %g m)", nm, cd->radius);
    if (spr_contact_params_check(&cd->params, msg, sizeof msg) != SPR_OK) REQ(0, "contact '%s': %s", nm, msg);
  }
  const sprGroundDef* g = &s->ground;
  REQ(finite_n(g->normal, 3) && isfinite(g->height) && v3_norm(g->normal) > 1e-12,
      "ground: normal must be finite and non-zero, height finite");
  for (int a = 0; a < s->nact; a++) {
    const sprSpecActuator* sa = &s->act[a];
    REQ(sa->plugin && sa->njoint >= 1 && sa->njoint <= SPR_ACT_MAXJOINT, "actuator %d: no plugin or joints", a);
    for (int k = 0; k < sa->njoint; k++)
      REQ(sa->joint[k] >= 0 && sa->joint[k] < s->njoint, "actuator '%s': joint %d does not exist", sa->name,
          sa->joint[k]);
  }
  return 0;
}
