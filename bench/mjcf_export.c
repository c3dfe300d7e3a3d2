/* sprung bench — mjcf_export.c: a compiled sprung model as MJCF for MuJoCo (see mjcf_export.h
 * for the element mapping). Uses the public sprung API only, plus MuJoCo for loading. */
#include "mjcf_export.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// ---------------------------------------------------------------- a growable text buffer

typedef struct {
  char* s;
  size_t n, cap;
  int failed;
} Buf;

static void put(Buf* b, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(Buf* b, const char* fmt, ...) {
  if (b->failed) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
    va_end(ap);
    if (k < 0) {
      b->failed = 1;
      return;
    }
    if ((size_t)k < b->cap - b->n) {
      b->n += (size_t)k;
      return;
    }
    size_t cap = 2 * b->cap + (size_t)k + 1;
    char* s = realloc(b->s, cap);
    if (!s) {
      b->failed = 1;
      return;
    }
    b->s = s;
    b->cap = cap;
  }
}

// a name as an XML attribute value (escapes & < > ")
static const char* xml_name(const char* s, char* out, size_t n) {
  size_t k = 0;
  for (; *s && k + 7 < n; s++) {
    const char* e = NULL;
    switch (*s) {
      case '&': e = "&amp;"; break;
      case '<': e = "&lt;"; break;
      case '>': e = "&gt;"; break;
      case '"': e = "&quot;"; break;
      default: break;
    }
    if (e) {
      size_t l = strlen(e);
      memcpy(out + k, e, l);
      k += l;
    } else {
      out[k++] = *s;
    }
  }
  out[k] = 0;
  return out;
}

// ---------------------------------------------------------------- small rotation helpers

// unit quaternion (w, x, y, z) of a row-major rotation matrix
static void rot_to_quat(const double* R, double* q) {
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = 2.0 * sqrt(tr + 1.0);
    q[0] = 0.25 * s;
    q[1] = (R[7] - R[5]) / s;
    q[2] = (R[2] - R[6]) / s;
    q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
    q[0] = (R[7] - R[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[1] + R[3]) / s;
    q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
    q[0] = (R[2] - R[6]) / s;
    q[1] = (R[1] + R[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[5] + R[7]) / s;
  } else {
    double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
    q[0] = (R[3] - R[1]) / s;
    q[1] = (R[2] + R[6]) / s;
    q[2] = (R[5] + R[7]) / s;
    q[3] = 0.25 * s;
  }
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; k++) q[k] /= n;
}

// o = R^T a
static void rot_tmul(const double* R, const double* a, double* o) {
  for (int i = 0; i < 3; i++) o[i] = R[i] * a[0] + R[3 + i] * a[1] + R[6 + i] * a[2];
}

static void quat_to_rot(const double* q, double* R) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z);
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = 1 - 2 * (x * x + z * z);
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = 1 - 2 * (x * x + y * y);
}

// ---------------------------------------------------------------- export

sprMjcfOptions spr_mjcf_options_default(void) {
  sprMjcfOptions o;
  memset(&o, 0, sizeof o);
  o.point_radius = 2e-3;
  o.friction = -1;
  o.integrator = -1;
  return o;
}

static double param(const sprModel* m, int a, const char* name) {
  int k = spr_plugin_param_index(m->act_plugin[a], name);
  return k == SPR_NONE ? NAN : m->act_param[m->act_paramadr[a] + k];
}

typedef struct {
  const sprModel* m;
  const sprData* d;
  const sprMjcfOptions* o;
  Buf* b;
  // the keyframe, in MuJoCo's qpos / qvel / ctrl order (the order joints are written)
  double *kq, *kv, *kc;
  int nkq, nkv, nkc;
  // per joint: extra damping and stiffness from plugins that map onto the joint
  double *jdamp, *jstiff, *jrest;
  int* jspring; // the joint has a passive spring (its own or a plugin's)
} Ctx;

static const char* G = "%.17g"; // every number exactly

static void num(Buf* b, double v) { put(b, G, v); }
static void vec3(Buf* b, const double* v) {
  num(b, v[0]);
  put(b, " ");
  num(b, v[1]);
  put(b, " ");
  num(b, v[2]);
}

static void joint_attrs(Ctx* c, int j) {
  const sprModel* m = c->m;
  Buf* b = c->b;
  int dof = m->jnt_dadr[j];
  put(b, " armature=\"");
  num(b, m->dof_armature[dof]);
  put(b, "\"");
  double damp = m->jnt_damping[j] + c->jdamp[j];
  if (damp != 0) {
    put(b, " damping=\"");
    num(b, damp);
    put(b, "\"");
  }
  if (c->jspring[j]) {
    // one spring per joint in MJCF: the joint's own (a plugin spring was folded in below)
    put(b, " stiffness=\"");
    num(b, m->jnt_stiffness[j] + c->jstiff[j]);
    put(b, "\"");
    double k = m->jnt_stiffness[j] + c->jstiff[j];
    double rest = k != 0 ? (m->jnt_stiffness[j] * m->jnt_rest[j] + c->jstiff[j] * c->jrest[j]) / k : 0;
    put(b, " springref=\"");
    num(b, rest);
    put(b, "\"");
  }
  if (m->jnt_limited[j]) {
    put(b, " limited=\"true\" range=\"");
    num(b, m->jnt_range[2 * j]);
    put(b, " ");
    num(b, m->jnt_range[2 * j + 1]);
    put(b, "\"");
    if (m->jnt_limit_k[j] > 0) {
      put(b, " solreflimit=\"");
      num(b, -m->jnt_limit_k[j]);
      put(b, " ");
      num(b, -m->jnt_limit_c[j]);
      put(b, "\"");
    }
  }
}

static void body(Ctx* c, int i, int depth) {
  const sprModel* m = c->m;
  const sprData* d = c->d;
  Buf* b = c->b;
  char nm[512];
  double q[4];
  const double* R = m->jnt_rot + 9 * i;
  rot_to_quat(R, q);
  put(b, "%*s<body name=\"%s\" pos=\"", 2 * depth, "", xml_name(m->body_name[i], nm, sizeof nm));
  vec3(b, m->jnt_pos + 3 * i);
  put(b, "\" quat=\"");
  num(b, q[0]);
  put(b, " ");
  num(b, q[1]);
  put(b, " ");
  num(b, q[2]);
  put(b, " ");
  num(b, q[3]);
  put(b, "\">\n");
  const double* I = m->body_inertia + 9 * i;
  // a massless frame, or a root welded to the world (sprung does not check its inertia, it has
  // no effect), has no <inertial>: MuJoCo refuses one with a zero or invalid tensor
  if (m->body_mass[i] > 0 && !(i == 0 && m->root_type == SPR_ROOT_FIXED)) {
    put(b, "%*s  <inertial pos=\"", 2 * depth, "");
    vec3(b, m->body_com + 3 * i);
    put(b, "\" mass=\"");
    num(b, m->body_mass[i]);
    put(b, "\" fullinertia=\"");
    num(b, I[0]);
    put(b, " ");
    num(b, I[4]);
    put(b, " ");
    num(b, I[8]);
    put(b, " ");
    num(b, I[1]);
    put(b, " ");
    num(b, I[2]);
    put(b, " ");
    num(b, I[5]);
    put(b, "\"/>\n");
  }

  if (i == 0) {
    // the root joint
    const double x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
    double a[3];
    const double* axes[3] = {NULL, NULL, NULL};
    const char* type[3] = {"slide", "slide", "hinge"};
    int n = 0;
    switch (m->root_type) {
      case SPR_ROOT_FIXED: break;
      case SPR_ROOT_SLIDER:
        axes[0] = m->jnt_axis;
        n = 1;
        break;
      case SPR_ROOT_PLANAR_XZ:
        axes[0] = x;
        axes[1] = z;
        n = 2;
        break;
      case SPR_ROOT_PLANAR_XZ_PITCH:
        axes[0] = x;
        axes[1] = z;
        axes[2] = y;
        n = 3;
        break;
      case SPR_ROOT_FLOATING: break;
    }
    for (int k = 0; k < n; k++) {
      rot_tmul(R, axes[k], a); // world axis in the root body frame
      put(b, "%*s  <joint name=\"%s\" type=\"%s\" axis=\"", 2 * depth, "", xml_name(m->q_name[k], nm, sizeof nm),
          type[k]);
      vec3(b, a);
      put(b, "\" armature=\"");
      num(b, m->dof_armature[k]);
      put(b, "\"/>\n");
      c->kq[c->nkq++] = d->q[k];
      c->kv[c->nkv++] = d->qd[k];
    }
    if (m->root_type == SPR_ROOT_FLOATING) {
      put(b, "%*s  <freejoint name=\"%s\"/>\n", 2 * depth, "", xml_name(m->jnt_name[0], nm, sizeof nm));
      double Rw[9], wl[3];
      quat_to_rot(d->q + 3, Rw);
      rot_tmul(Rw, d->qd + 3, wl);
      for (int k = 0; k < 7; k++) c->kq[c->nkq++] = d->q[k];
      for (int k = 0; k < 3; k++) c->kv[c->nkv++] = d->qd[k];
      for (int k = 0; k < 3; k++) c->kv[c->nkv++] = wl[k];
    }
  } else if (m->jnt_type[i] != SPR_JOINT_FIXED) {
    put(b, "%*s  <joint name=\"%s\" type=\"%s\" axis=\"", 2 * depth, "", xml_name(m->jnt_name[i], nm, sizeof nm),
        m->jnt_type[i] == SPR_JOINT_REVOLUTE ? "hinge" : "slide");
    vec3(b, m->jnt_axis + 3 * i);
    put(b, "\"");
    joint_attrs(c, i);
    put(b, "/>\n");
    c->kq[c->nkq++] = d->q[m->jnt_qadr[i]];
    c->kv[c->nkv++] = d->qd[m->jnt_dadr[i]];
  }

  // contacts on this body
  for (int k = 0; k < m->ncontact; k++) {
    if (m->con_body[k] != i) continue;
    const sprContactParams* p = &m->con_params[k];
    double r = m->con_radius[k], pos[3];
    memcpy(pos, m->con_pos + 3 * k, sizeof pos);
    if (!(r > 0)) {
      // a point: a small sphere whose lowest point (towards the ground) is the point at the start
      double nb[3];
      r = c->o->point_radius;
      rot_tmul(d->body_xrot + 9 * i, m->ground.normal, nb);
      for (int e = 0; e < 3; e++) pos[e] += r * nb[e];
    }
    double mu = c->o->friction >= 0 ? c->o->friction : (p->friction == SPR_FRICTION_NONE ? 0 : p->mu_s);
    put(b, "%*s  <geom name=\"%s\" type=\"sphere\" size=\"", 2 * depth, "", xml_name(m->con_name[k], nm, sizeof nm));
    num(b, r);
    put(b, "\" pos=\"");
    vec3(b, pos);
    put(b, "\" contype=\"1\" conaffinity=\"0\" condim=\"%d\" friction=\"", mu > 0 ? 3 : 1);
    num(b, mu);
    put(b, " 0.005 0.0001\"");
    if (c->o->contact_k > 0) {
      put(b, " solref=\"");
      num(b, -c->o->contact_k);
      put(b, " ");
      num(b, -c->o->contact_c);
      put(b, "\"");
    }
    if (c->o->contact_d > 0) {
      put(b, " solimp=\"");
      num(b, c->o->contact_d);
      put(b, " ");
      num(b, c->o->contact_d);
      put(b, " 0.001 0.5 2\"");
    }
    put(b, "/>\n");
  }
  for (int k = i + 1; k < m->nbody; k++)
    if (m->body_parent[k] == i) body(c, k, depth + 1);
  put(b, "%*s</body>\n", 2 * depth, "");
}

// URDF fixed-axis roll, pitch, yaw of a rotation: R = Rz(y) Ry(p) Rx(r)
static void rot_to_rpy(const double* R, double* rpy) {
  double sp = -R[6];
  if (sp > 1) sp = 1;
  if (sp < -1) sp = -1;
  rpy[1] = asin(sp);
  if (fabs(sp) < 1 - 1e-12) {
    rpy[0] = atan2(R[7], R[8]);
    rpy[2] = atan2(R[3], R[0]);
  } else {
    rpy[0] = atan2(-R[5], R[4]);
    rpy[2] = 0;
  }
}

// the mechanism as URDF: links with their inertials, joints with origins and axes
static char* export_urdf(const sprModel* m, char* err, size_t errsz) {
  if (m->root_type != SPR_ROOT_FIXED || m->ncontact || m->nact) {
    snprintf(err, errsz, "URDF export: fixed root, no contacts and no actuators only");
    return NULL;
  }
  for (int j = 1; j < m->njoint; j++)
    if (m->jnt_stiffness[j] != 0 || m->jnt_limited[j] || m->dof_armature[m->jnt_dadr[j]] != 0 ||
        m->jnt_damping[j] != 0) {
      snprintf(err, errsz, "URDF export: joint '%s' has a spring, damper, limit or armature", m->jnt_name[j]);
      return NULL;
    }
  Buf b = {NULL, 0, 0, 0};
  Buf* B = &b;
  char nm[512], nm2[512], nm3[512];
  put(B, "<?xml version=\"1.0\"?>\n<!-- generated by sprung's bench/mjcf_export.c from the compiled model '%s' -->\n",
      m->name ? m->name : "");
  put(B, "<robot name=\"%s\">\n", xml_name(m->name ? m->name : "sprung", nm, sizeof nm));
  put(B,
      "  <mujoco><compiler angle=\"radian\" inertiafromgeom=\"false\" fusestatic=\"false\" "
      "discardvisual=\"true\"/></mujoco>\n");
  for (int i = 0; i < m->nbody; i++) {
    const double* I = m->body_inertia + 9 * i;
    put(B, "  <link name=\"%s\"><inertial><origin xyz=\"", xml_name(m->body_name[i], nm, sizeof nm));
    vec3(B, m->body_com + 3 * i);
    put(B, "\"/><mass value=\"");
    num(B, m->body_mass[i]);
    put(B, "\"/><inertia ixx=\"");
    num(B, I[0]);
    put(B, "\" iyy=\"");
    num(B, I[4]);
    put(B, "\" izz=\"");
    num(B, I[8]);
    put(B, "\" ixy=\"");
    num(B, I[1]);
    put(B, "\" ixz=\"");
    num(B, I[2]);
    put(B, "\" iyz=\"");
    num(B, I[5]);
    put(B, "\"/></inertial></link>\n");
  }
  for (int i = 1; i < m->nbody; i++) {
    double rpy[3];
    rot_to_rpy(m->jnt_rot + 9 * i, rpy);
    const char* type = m->jnt_type[i] == SPR_JOINT_REVOLUTE    ? "continuous"
                       : m->jnt_type[i] == SPR_JOINT_PRISMATIC ? "prismatic"
                                                               : "fixed";
    put(B, "  <joint name=\"%s\" type=\"%s\"><parent link=\"%s\"/><child link=\"%s\"/><origin xyz=\"",
        xml_name(m->jnt_name[i], nm, sizeof nm), type, xml_name(m->body_name[m->body_parent[i]], nm2, sizeof nm2),
        xml_name(m->body_name[i], nm3, sizeof nm3));
    vec3(B, m->jnt_pos + 3 * i);
    put(B, "\" rpy=\"");
    vec3(B, rpy);
    put(B, "\"/><axis xyz=\"");
    vec3(B, m->jnt_axis + 3 * i);
    put(B, "\"/>%s</joint>\n",
        m->jnt_type[i] == SPR_JOINT_PRISMATIC ? "<limit lower=\"-1e9\" upper=\"1e9\" effort=\"0\" velocity=\"0\"/>"
                                              : "");
  }
  put(B, "</robot>\n");
  if (b.failed) {
    free(b.s);
    snprintf(err, errsz, "out of memory writing the URDF text");
    return NULL;
  }
  return b.s;
}

char* spr_mjcf_export(const sprModel* m, const sprData* d_in, const sprMjcfOptions* opt, char* err, size_t errsz) {
  sprMjcfOptions o = opt ? *opt : spr_mjcf_options_default();
  if (o.urdf) return export_urdf(m, err, errsz);
  sprData* own = NULL;
  const sprData* d = d_in;
  if (!d) {
    own = spr_data_new(m, err, errsz);
    if (!own) return NULL;
    d = own;
  }
  if (spr_forward(m, (sprData*)d) != SPR_OK) { // kinematics of the given state
    snprintf(err, errsz, "%s", d->error);
    spr_data_free(own);
    return NULL;
  }
  Buf b = {NULL, 0, 0, 0};
  Ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.d = d;
  c.o = &o;
  c.b = &b;
  size_t nk = (size_t)(m->nq + m->nv + m->nx + m->nact + 8);
  c.kq = calloc(nk, sizeof(double));
  c.kv = calloc(nk, sizeof(double));
  c.kc = calloc(nk, sizeof(double));
  c.jdamp = calloc((size_t)m->njoint, sizeof(double));
  c.jstiff = calloc((size_t)m->njoint, sizeof(double));
  c.jrest = calloc((size_t)m->njoint, sizeof(double));
  c.jspring = calloc((size_t)m->njoint, sizeof(int));
  char* out = NULL;
  if (!c.kq || !c.kv || !c.kc || !c.jdamp || !c.jstiff || !c.jrest || !c.jspring) {
    snprintf(err, errsz, "out of memory");
    goto done;
  }
  for (int j = 1; j < m->njoint; j++) c.jspring[j] = m->jnt_stiffness[j] != 0;

  // plugins that fold into joint attributes, and a check that every plugin has a port
  for (int a = 0; a < m->nact; a++) {
    const char* pn = m->act_plugin[a]->name;
    int j = m->act_joint[SPR_ACT_MAXJOINT * a];
    if (strcmp(pn, "stiff") == 0) {
      double z = param(m, a, "N") * param(m, a, "ratio");
      c.jdamp[j] += z * z * param(m, a, "b");
    } else if (strcmp(pn, "spring") == 0) {
      if (c.jstiff[j] != 0) {
        snprintf(err, errsz, "joint '%s' has two spring plugins: MJCF has one spring per joint", m->jnt_name[j]);
        goto done;
      }
      c.jstiff[j] = param(m, a, "k");
      c.jrest[j] = param(m, a, "rest");
      c.jdamp[j] += param(m, a, "c");
      c.jspring[j] = 1;
    } else if (strcmp(pn, "bsea") != 0) {
      snprintf(err, errsz, "actuator '%s': plugin '%s' has no MJCF port (bsea, stiff, spring)", m->act_name[a], pn);
      goto done;
    }
  }

  char nm[512], nm2[512];
  int integ = o.integrator >= 0 ? o.integrator : (int)m->opt.integrator;
  put(&b, "<!-- generated by sprung's bench/mjcf_export.c from the compiled model '%s' -->\n", m->name ? m->name : "");
  put(&b, "<mujoco model=\"%s\">\n", xml_name(m->name ? m->name : "sprung", nm, sizeof nm));
  put(&b, "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n");
  put(&b, "  <option timestep=\"");
  num(&b, o.timestep > 0 ? o.timestep : m->opt.timestep);
  put(&b, "\" gravity=\"");
  vec3(&b, m->opt.gravity);
  put(&b, "\" integrator=\"%s\"/>\n", integ == SPR_INTEGRATOR_RK4 ? "RK4" : "Euler");
  put(&b, "  <worldbody>\n");
  if (m->ncontact > 0) {
    // the ground plane: its z axis along the normal, through normal * height; it adds no
    // friction or solver parameters of its own (friction 0 loses the max, solmix 0 the mix)
    const double* n = m->ground.normal;
    double q[4], ax[3] = {-n[1], n[0], 0}, s = sqrt(n[0] * n[0] + n[1] * n[1]);
    if (s < 1e-15) {
      q[0] = n[2] > 0 ? 1 : 0;
      q[1] = n[2] > 0 ? 0 : 1;
      q[2] = q[3] = 0;
    } else {
      double ang = atan2(s, n[2]);
      q[0] = cos(0.5 * ang);
      for (int k = 0; k < 3; k++) q[k + 1] = sin(0.5 * ang) * (k < 2 ? ax[k] / s : 0);
    }
    double p[3] = {n[0] * m->ground.height, n[1] * m->ground.height, n[2] * m->ground.height};
    put(&b, "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" pos=\"");
    vec3(&b, p);
    put(&b, "\" quat=\"");
    num(&b, q[0]);
    put(&b, " ");
    num(&b, q[1]);
    put(&b, " ");
    num(&b, q[2]);
    put(&b, " ");
    num(&b, q[3]);
    put(&b, "\" contype=\"0\" conaffinity=\"1\" friction=\"0 0 0\" solmix=\"0\"/>\n");
  }
  body(&c, 0, 2);
  // b-SEA motors: a hinge each on a massless body of the world (the motor is an internal
  // coordinate in sprung: no inertial coupling to the links), armature B minus the body's own
  const double Imot = 1e-12, mmot = 1e-9;
  for (int a = 0; a < m->nact; a++) {
    if (strcmp(m->act_plugin[a]->name, "bsea") != 0) continue;
    double z = param(m, a, "N") * param(m, a, "ratio");
    double B = z * z * (param(m, a, "J_rotor") + param(m, a, "J_gear"));
    char mn[600];
    snprintf(mn, sizeof mn, "%s/motor", m->act_name[a]);
    put(&b, "    <body name=\"%s\">\n", xml_name(mn, nm, sizeof nm));
    put(&b, "      <inertial pos=\"0 0 0\" mass=\"");
    num(&b, mmot);
    put(&b, "\" diaginertia=\"");
    num(&b, Imot);
    put(&b, " ");
    num(&b, Imot);
    put(&b, " ");
    num(&b, Imot);
    put(&b, "\"/>\n      <joint name=\"%s\" type=\"hinge\" axis=\"0 1 0\" armature=\"", nm);
    num(&b, B - Imot);
    put(&b, "\"");
    double bm = z * z * param(m, a, "b");
    if (bm != 0) {
      put(&b, " damping=\"");
      num(&b, bm);
      put(&b, "\"");
    }
    put(&b, "/>\n    </body>\n");
    int x = m->act_xadr[a];
    c.kq[c.nkq++] = d->x[x];
    c.kv[c.nkv++] = d->xd[x];
  }
  put(&b, "  </worldbody>\n");

  // series springs of the b-SEAs: tendon length psi - q, relaxed at 0
  int any = 0;
  for (int a = 0; a < m->nact; a++) {
    if (strcmp(m->act_plugin[a]->name, "bsea") != 0) continue;
    if (!any) put(&b, "  <tendon>\n");
    any = 1;
    char tn[600], mn[600];
    snprintf(tn, sizeof tn, "%s/spring", m->act_name[a]);
    snprintf(mn, sizeof mn, "%s/motor", m->act_name[a]);
    put(&b, "    <fixed name=\"%s\" stiffness=\"", xml_name(tn, nm, sizeof nm));
    num(&b, param(m, a, "k"));
    put(&b, "\" damping=\"");
    num(&b, param(m, a, "c"));
    put(&b, "\" springlength=\"0\">\n");
    put(&b, "      <joint joint=\"%s\" coef=\"1\"/>\n", xml_name(mn, nm, sizeof nm));
    put(&b, "      <joint joint=\"%s\" coef=\"-1\"/>\n",
        xml_name(m->jnt_name[m->act_joint[SPR_ACT_MAXJOINT * a]], nm2, sizeof nm2));
    put(&b, "    </fixed>\n");
  }
  if (any) put(&b, "  </tendon>\n");

  // position loops: force = kpj (ctrl - pos) - kdj vel, ctrl = the setpoint (keyframe)
  any = 0;
  for (int a = 0; a < m->nact; a++) {
    const char* pn = m->act_plugin[a]->name;
    int bsea = strcmp(pn, "bsea") == 0;
    if (!bsea && strcmp(pn, "stiff") != 0) continue;
    if (!any) put(&b, "  <actuator>\n");
    any = 1;
    double z = param(m, a, "N") * param(m, a, "ratio");
    double kpj = z * z * param(m, a, "kp"), kdj = z * z * param(m, a, "kd");
    double hold = param(m, a, "hold"), target = param(m, a, "target");
    double set = target;
    if (hold != 0) set += hold / kpj + (bsea ? hold / param(m, a, "k") : 0);
    char mn[600];
    snprintf(mn, sizeof mn, "%s/motor", m->act_name[a]);
    const char* jn = bsea ? mn : m->jnt_name[m->act_joint[SPR_ACT_MAXJOINT * a]];
    put(&b,
        "    <general name=\"%s\" joint=\"%s\" ctrllimited=\"false\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"",
        xml_name(m->act_name[a], nm, sizeof nm), xml_name(jn, nm2, sizeof nm2));
    num(&b, kpj);
    put(&b, "\" biasprm=\"0 ");
    num(&b, -kpj);
    put(&b, " ");
    num(&b, -kdj);
    put(&b, "\"");
    double tmax = param(m, a, "tau_max") * param(m, a, "ratio");
    if (isfinite(tmax)) {
      put(&b, " forcelimited=\"true\" forcerange=\"");
      num(&b, -tmax);
      put(&b, " ");
      num(&b, tmax);
      put(&b, "\"");
    }
    put(&b, "/>\n");
    c.kc[c.nkc++] = set;
  }
  if (any) put(&b, "  </actuator>\n");

  put(&b, "  <keyframe>\n    <key name=\"initial\" time=\"");
  num(&b, d->time);
  put(&b, "\" qpos=\"");
  for (int k = 0; k < c.nkq; k++) {
    if (k) put(&b, " ");
    num(&b, c.kq[k]);
  }
  put(&b, "\" qvel=\"");
  for (int k = 0; k < c.nkv; k++) {
    if (k) put(&b, " ");
    num(&b, c.kv[k]);
  }
  put(&b, "\"");
  if (c.nkc) {
    put(&b, " ctrl=\"");
    for (int k = 0; k < c.nkc; k++) {
      if (k) put(&b, " ");
      num(&b, c.kc[k]);
    }
    put(&b, "\"");
  }
  put(&b, "/>\n  </keyframe>\n</mujoco>\n");
  if (b.failed) {
    snprintf(err, errsz, "out of memory writing the MJCF text");
    goto done;
  }
  out = b.s;
  b.s = NULL;
done:
  free(b.s);
  free(c.kq);
  free(c.kv);
  free(c.kc);
  free(c.jdamp);
  free(c.jstiff);
  free(c.jrest);
  free(c.jspring);
  spr_data_free(own);
  return out;
}

mjModel* spr_mjcf_load(const char* xml, char* err, size_t errsz) {
  mjVFS* vfs = malloc(sizeof(mjVFS));
  if (!vfs) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  mj_defaultVFS(vfs);
  const char* name = "sprung_export.xml";
  int n = (int)strlen(xml);
  mjModel* mm = NULL;
  if (mj_makeEmptyFileVFS(vfs, name, n) != 0) {
    snprintf(err, errsz, "MuJoCo VFS: cannot make a file of %d bytes", n);
  } else {
    memcpy(vfs->filedata[mj_findFileVFS(vfs, name)], xml, (size_t)n);
    char e[1000] = "";
    mm = mj_loadXML(name, vfs, e, sizeof e);
    if (!mm) snprintf(err, errsz, "MuJoCo: %s", e);
  }
  mj_deleteVFS(vfs);
  free(vfs);
  return mm;
}

void spr_mjcf_apply_options(const sprModel* m, const sprMjcfOptions* opt, mjModel* mm) {
  sprMjcfOptions o = opt ? *opt : spr_mjcf_options_default();
  int integ = o.integrator >= 0 ? o.integrator : (int)m->opt.integrator;
  mm->opt.timestep = o.timestep > 0 ? o.timestep : m->opt.timestep;
  for (int k = 0; k < 3; k++) mm->opt.gravity[k] = m->opt.gravity[k];
  mm->opt.integrator = integ == SPR_INTEGRATOR_RK4 ? mjINT_RK4 : mjINT_EULER;
}

// ---------------------------------------------------------------- state maps

static int joint_adr(const mjModel* mm, const char* name, int* qadr, int* vadr, char* err, size_t errsz) {
  int j = mj_name2id(mm, mjOBJ_JOINT, name);
  if (j < 0) {
    snprintf(err, errsz, "MuJoCo model has no joint '%s'", name);
    return -1;
  }
  *qadr = mm->jnt_qposadr[j];
  *vadr = mm->jnt_dofadr[j];
  return 0;
}

int spr_mjcf_map(const sprModel* m, const mjModel* mm, sprMjcfMap* map, char* err, size_t errsz) {
  memset(map, 0, sizeof *map);
  map->nq = m->nq;
  map->nv = m->nv;
  map->nx = m->nx;
  map->floating = m->root_type == SPR_ROOT_FLOATING;
  map->qpos = calloc((size_t)m->nq + 1, sizeof(int));
  map->qvel = calloc((size_t)m->nv + 1, sizeof(int));
  map->xpos = calloc((size_t)m->nx + 1, sizeof(int));
  map->xvel = calloc((size_t)m->nx + 1, sizeof(int));
  if (!map->qpos || !map->qvel || !map->xpos || !map->xvel) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  int qa, va;
  if (map->floating) {
    if (joint_adr(mm, m->jnt_name[0], &qa, &va, err, errsz)) return -1;
    for (int k = 0; k < 7; k++) map->qpos[k] = qa + k;
    for (int k = 0; k < 6; k++) map->qvel[k] = va + k;
  } else {
    for (int k = 0; k < m->jnt_nq[0]; k++) {
      if (joint_adr(mm, m->q_name[k], &qa, &va, err, errsz)) return -1;
      map->qpos[k] = qa;
      map->qvel[k] = va;
    }
  }
  for (int j = 1; j < m->njoint; j++) {
    if (m->jnt_nq[j] == 0) continue;
    if (joint_adr(mm, m->jnt_name[j], &qa, &va, err, errsz)) return -1;
    map->qpos[m->jnt_qadr[j]] = qa;
    map->qvel[m->jnt_dadr[j]] = va;
  }
  for (int a = 0; a < m->nact; a++) {
    if (m->act_plugin[a]->ncoord == 0) continue;
    char mn[600];
    snprintf(mn, sizeof mn, "%s/motor", m->act_name[a]);
    if (joint_adr(mm, mn, &qa, &va, err, errsz)) return -1;
    map->xpos[m->act_xadr[a]] = qa;
    map->xvel[m->act_xadr[a]] = va;
  }
  return 0;
}

void spr_mjcf_map_free(sprMjcfMap* map) {
  free(map->qpos);
  free(map->qvel);
  free(map->xpos);
  free(map->xvel);
  memset(map, 0, sizeof *map);
}

void spr_mjcf_put_state(const sprModel* m, const sprData* d, const sprMjcfMap* map, const mjModel* mm, mjData* md) {
  (void)mm;
  md->time = d->time;
  for (int k = 0; k < m->nq; k++) md->qpos[map->qpos[k]] = d->q[k];
  for (int k = 0; k < m->nv; k++) md->qvel[map->qvel[k]] = d->qd[k];
  if (map->floating) {
    double R[9], wl[3];
    quat_to_rot(d->q + 3, R);
    rot_tmul(R, d->qd + 3, wl);
    for (int k = 0; k < 3; k++) md->qvel[map->qvel[3 + k]] = wl[k];
  }
  for (int k = 0; k < m->nx; k++) {
    md->qpos[map->xpos[k]] = d->x[k];
    md->qvel[map->xvel[k]] = d->xd[k];
  }
}

void spr_mjcf_reset(const sprModel* m, const sprData* d, const sprMjcfMap* map, const mjModel* mm, mjData* md) {
  if (mm->nkey > 0) {
    mj_resetDataKeyframe(mm, md, 0);
  } else {
    mj_resetData(mm, md);
    spr_mjcf_put_state(m, d, map, mm, md);
  }
}

void spr_mjcf_get_accel(const sprModel* m, const sprMjcfMap* map, const mjModel* mm, const mjData* md, double* out) {
  (void)mm;
  for (int k = 0; k < m->nv; k++) out[k] = md->qacc[map->qvel[k]];
  if (map->floating) {
    // MuJoCo: d/dt of the local angular velocity; sprung: of the world one (R wl' = w')
    double R[9], wl[3];
    quat_to_rot(md->qpos + map->qpos[3], R);
    for (int k = 0; k < 3; k++) wl[k] = out[3 + k];
    for (int i = 0; i < 3; i++) out[3 + i] = R[3 * i] * wl[0] + R[3 * i + 1] * wl[1] + R[3 * i + 2] * wl[2];
  }
  for (int k = 0; k < m->nx; k++) out[m->nv + k] = md->qacc[map->xvel[k]];
}
