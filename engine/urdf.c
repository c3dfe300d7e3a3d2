/* sprung — engine/urdf.c: URDF into a spec, with libxml2.
 *
 * Pass 1 reads links, pass 2 joints, pass 3 the <sprung:*> extension elements (plugins first,
 * then the rest in document order), so an extension may refer to any link or joint. Every
 * error names the file, the line and the element. Extension elements are dispatched through
 * one table (kExtensions below): a new element is one function and one row. */
#include <errno.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"
#include "sprung/units.h"

#define SPRUNG_NS "https://sprung.dev/urdf"

typedef struct {
  const char* file;    // for messages
  char dir[1024];      // directory of the file, for relative plugin paths
  sprSpec* s;
  char* err;
  size_t errsz;
  int failed;
  int* massless;       // per body id: the link had no inertial (a frame)
  int nmassless;
} Ctx;

static void fail_at(Ctx* c, xmlNodePtr n, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static void fail_at(Ctx* c, xmlNodePtr n, const char* fmt, ...) {
  if (c->failed) return;
  c->failed = 1;
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  xmlChar* nm = n ? xmlGetProp(n, (const xmlChar*)"name") : NULL;
  char tag[160];
  if (n && nm)
    snprintf(tag, sizeof tag, "<%s%s%s name=\"%s\">", n->ns && n->ns->prefix ? (const char*)n->ns->prefix : "",
             n->ns && n->ns->prefix ? ":" : "", (const char*)n->name, (const char*)nm);
  else if (n)
    snprintf(tag, sizeof tag, "<%s%s%s>", n->ns && n->ns->prefix ? (const char*)n->ns->prefix : "",
             n->ns && n->ns->prefix ? ":" : "", (const char*)n->name);
  else
    tag[0] = 0;
  xmlFree(nm);
  spr__err(c->err, c->errsz, "%s:%ld: %s%s%s", c->file, n ? (long)xmlGetLineNo(n) : 0L, tag, tag[0] ? ": " : "", msg);
}

static void warn_at(Ctx* c, xmlNodePtr n, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static void warn_at(Ctx* c, xmlNodePtr n, const char* fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  spr__log(SPR_LOG_WARNING, "%s:%ld: %s", c->file, (long)xmlGetLineNo(n), msg);
}

// name of a <sprung:...> element without its prefix, or NULL for other elements
static const char* ext_name(xmlNodePtr n) {
  if (n->type != XML_ELEMENT_NODE) return NULL;
  if (n->ns && ((n->ns->prefix && strcmp((const char*)n->ns->prefix, "sprung") == 0) ||
                (n->ns->href && strcmp((const char*)n->ns->href, SPRUNG_NS) == 0)))
    return (const char*)n->name;
  if (strncmp((const char*)n->name, "sprung:", 7) == 0) return (const char*)n->name + 7;
  return NULL;
}

static int is_elem(xmlNodePtr n, const char* name) {
  return n->type == XML_ELEMENT_NODE && !ext_name(n) && strcmp((const char*)n->name, name) == 0;
}

static xmlNodePtr child(xmlNodePtr n, const char* name) {
  for (xmlNodePtr k = n->children; k; k = k->next)
    if (is_elem(k, name)) return k;
  return NULL;
}

// attribute as a new string (caller frees with xmlFree) or NULL
static char* attr(xmlNodePtr n, const char* name) { return (char*)xmlGetProp(n, (const xmlChar*)name); }

// read a number (with an optional unit suffix fitting si_unit) from attribute name
static int num_attr(Ctx* c, xmlNodePtr n, const char* name, const char* si_unit, int required, double* out) {
  char* v = attr(n, name);
  if (!v) {
    if (required) fail_at(c, n, "attribute '%s' is missing", name);
    return required ? -1 : 0;
  }
  char msg[256];
  int rc = 1;
  if (spr_parse_quantity(v, si_unit, out, msg, sizeof msg) != SPR_OK) {
    fail_at(c, n, "attribute %s: %s", name, msg);
    rc = -1;
  }
  xmlFree(v);
  return rc;
}

// read exactly count numbers from attribute name (space separated); 0 if absent
static int vec_attr(Ctx* c, xmlNodePtr n, const char* name, int count, double* out) {
  char* v = attr(n, name);
  if (!v) return 0;
  char* p = v;
  int k = 0, rc = 1;
  for (; k < count; k++) {
    char* end;
    double x = strtod(p, &end);
    if (end == p || !isfinite(x)) break;
    out[k] = x;
    p = end;
  }
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
  if (k != count || *p) {
    fail_at(c, n, "attribute %s=\"%s\" must be %d numbers", name, v, count);
    rc = -1;
  }
  xmlFree(v);
  return rc;
}

static int read_origin(Ctx* c, xmlNodePtr parent, double* xyz, double* rpy) {
  xmlNodePtr o = child(parent, "origin");
  if (!o) return 0;
  if (vec_attr(c, o, "xyz", 3, xyz) < 0 || vec_attr(c, o, "rpy", 3, rpy) < 0) return -1;
  return 0;
}

// ---------------------------------------------------------------- links and joints

static const char* const kIgnoredLinkChildren[] = {"visual", "collision", "self_collision_checking", NULL};
static const char* const kIgnoredJointChildren[] = {"mimic", "calibration", "safety_controller", NULL};
static const char* const kIgnoredTop[] = {"material", "transmission", "gazebo", NULL};

static int in_list(const char* const* list, const char* s) {
  for (int i = 0; list[i]; i++)
    if (strcmp(list[i], s) == 0) return 1;
  return 0;
}

static void read_link(Ctx* c, xmlNodePtr n) {
  char* name = attr(n, "name");
  if (!name || !name[0]) {
    fail_at(c, n, "link has no name");
    xmlFree(name);
    return;
  }
  sprBodyDef b = spr_body_def_default();
  b.name = name;
  b.mass = 0;
  memset(b.inertia, 0, sizeof b.inertia);
  for (xmlNodePtr k = n->children; k && !c->failed; k = k->next) {
    if (k->type != XML_ELEMENT_NODE || ext_name(k)) continue;
    const char* tag = (const char*)k->name;
    if (strcmp(tag, "inertial") == 0) {
      double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
      if (read_origin(c, k, xyz, rpy)) break;
      xmlNodePtr mass = child(k, "mass");
      xmlNodePtr in = child(k, "inertia");
      if (!mass) { fail_at(c, k, "inertial has no <mass>"); break; }
      if (!in) { fail_at(c, k, "inertial has no <inertia>"); break; }
      if (num_attr(c, mass, "value", "kg", 1, &b.mass) < 0) break;
      double I[6] = {0};
      static const char* const keys[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
      for (int i = 0; i < 6; i++)
        if (num_attr(c, in, keys[i], "kg*m^2", i < 3, &I[i]) < 0) break;
      if (c->failed) break;
      // inertia given in the inertial frame (rotated by rpy): I_body = R I R^T
      double R[9], A[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]}, T[9], B[9];
      m3_from_rpy(R, rpy);
      m3_mul(T, R, A);
      m3_mult(B, T, R);
      b.inertia[0] = B[0]; b.inertia[1] = B[4]; b.inertia[2] = B[8];
      b.inertia[3] = B[1]; b.inertia[4] = B[2]; b.inertia[5] = B[5];
      v3_copy(b.com, xyz);
    } else if (!in_list(kIgnoredLinkChildren, tag)) {
      warn_at(c, k, "link '%s': unknown element <%s> ignored", name, tag);
    }
  }
  if (!c->failed) {
    // a link without mass is a frame: allowed only as a leaf on a fixed joint (dropped) or as
    // a "world" root; it is added with a placeholder and resolved after the joints are read
    int frame = b.mass == 0 && b.inertia[0] == 0 && b.inertia[1] == 0 && b.inertia[2] == 0 && !child(n, "inertial");
    char msg[256];
    if (!frame && spr__check_body(&b, msg, sizeof msg)) {
      fail_at(c, n, "%s", msg);
    } else {
      sprBodyDef add = b;
      if (frame) {
        add.mass = 1.0;
        add.inertia[0] = add.inertia[1] = add.inertia[2] = 1.0;
        add.inertia[3] = add.inertia[4] = add.inertia[5] = 0.0;
      }
      int id = spr_spec_add_body(c->s, &add);
      if (id == SPR_NONE) {
        fail_at(c, n, "%s", spr_spec_error(c->s));
      } else {
        int* nm = realloc(c->massless, (size_t)(id + 1) * sizeof(int));
        if (!nm) {
          fail_at(c, n, "out of memory");
        } else {
          c->massless = nm;
          c->massless[id] = frame;
          c->nmassless = id + 1;
        }
      }
    }
  }
  xmlFree(name);
}

typedef struct {
  xmlNodePtr node;
  char* name;
  char* parent;
  char* child;
  sprJointDef def;
  int massless_child;
} PendingJoint;

static int read_joint_ext(Ctx* c, xmlNodePtr e, sprJointDef* j);

static void read_joint(Ctx* c, xmlNodePtr n, PendingJoint* pj) {
  memset(pj, 0, sizeof *pj);
  pj->node = n;
  pj->def = spr_joint_def_default();
  pj->name = attr(n, "name");
  char* type = attr(n, "type");
  if (!pj->name || !pj->name[0]) {
    fail_at(c, n, "joint has no name");
    xmlFree(type);
    return;
  }
  if (!type) {
    fail_at(c, n, "joint '%s' has no type", pj->name);
    return;
  }
  sprJointDef* j = &pj->def;
  j->limited = 0;
  if (strcmp(type, "revolute") == 0) {
    j->type = SPR_JOINT_REVOLUTE;
    j->limited = 1;
  } else if (strcmp(type, "continuous") == 0) {
    j->type = SPR_JOINT_REVOLUTE;
  } else if (strcmp(type, "prismatic") == 0) {
    j->type = SPR_JOINT_PRISMATIC;
    j->limited = 1;
  } else if (strcmp(type, "fixed") == 0) {
    j->type = SPR_JOINT_FIXED;
  } else {
    fail_at(c, n, "joint type '%s' is not supported (revolute, continuous, prismatic, fixed; the root joint is set with <sprung:root>)", type);
    xmlFree(type);
    return;
  }
  int needs_limit = j->limited;
  xmlFree(type);
  j->axis[0] = 1; j->axis[1] = 0; j->axis[2] = 0; // URDF default axis
  xmlNodePtr p = child(n, "parent"), ch = child(n, "child");
  if (!p || !(pj->parent = attr(p, "link"))) {
    fail_at(c, n, "joint '%s' has no <parent link=...>", pj->name);
    return;
  }
  if (!ch || !(pj->child = attr(ch, "link"))) {
    fail_at(c, n, "joint '%s' has no <child link=...>", pj->name);
    return;
  }
  if (read_origin(c, n, j->pos, j->rpy)) return;
  for (xmlNodePtr k = n->children; k && !c->failed; k = k->next) {
    if (k->type != XML_ELEMENT_NODE) continue;
    const char* en = ext_name(k);
    if (en) {
      if (strcmp(en, "joint") == 0)
        read_joint_ext(c, k, j);
      else
        warn_at(c, k, "joint '%s': unknown element <sprung:%s> ignored", pj->name, en);
      continue;
    }
    const char* tag = (const char*)k->name;
    if (strcmp(tag, "axis") == 0) {
      if (vec_attr(c, k, "xyz", 3, j->axis) < 0) return;
      if (v3_norm(j->axis) < 1e-12) {
        fail_at(c, k, "joint '%s': axis is zero", pj->name);
        return;
      }
    } else if (strcmp(tag, "limit") == 0) {
      if (needs_limit) {
        const char* u = j->type == SPR_JOINT_PRISMATIC ? "m" : "rad";
        if (num_attr(c, k, "lower", u, 0, &j->lower) < 0 || num_attr(c, k, "upper", u, 0, &j->upper) < 0) return;
        if (j->lower > j->upper) {
          fail_at(c, k, "joint '%s': lower limit %g is above upper limit %g", pj->name, j->lower, j->upper);
          return;
        }
        if (j->lower == 0 && j->upper == 0) j->limited = 0; // URDF: no range given
        needs_limit = 0;
      }
    } else if (strcmp(tag, "dynamics") == 0) {
      if (num_attr(c, k, "damping", NULL, 0, &j->damping) < 0) return;
      double fr = 0;
      if (num_attr(c, k, "friction", NULL, 0, &fr) < 0) return;
      if (fr != 0) warn_at(c, k, "joint '%s': dry friction is not modelled; friction=\"%g\" ignored", pj->name, fr);
    } else if (strcmp(tag, "parent") == 0 || strcmp(tag, "child") == 0 || strcmp(tag, "origin") == 0) {
    } else if (!in_list(kIgnoredJointChildren, tag)) {
      warn_at(c, k, "joint '%s': unknown element <%s> ignored", pj->name, tag);
    }
  }
  if (!c->failed && needs_limit) {
    fail_at(c, n, "joint '%s' is %s and needs a <limit> (use type=\"continuous\" for an unlimited revolute joint)",
            pj->name, j->type == SPR_JOINT_PRISMATIC ? "prismatic" : "revolute");
  }
}

// <sprung:joint> attributes (inside a <joint> or at robot level with name=)
static int read_joint_ext(Ctx* c, xmlNodePtr e, sprJointDef* j) {
  const char* lin = j->type == SPR_JOINT_PRISMATIC ? "N/m" : "N*m/rad";
  const char* pos = j->type == SPR_JOINT_PRISMATIC ? "m" : "rad";
  struct { const char* key; double* field; const char* unit; } f[] = {
      {"stiffness", &j->stiffness, lin}, {"rest", &j->rest, pos}, {"damping", &j->damping, NULL},
      {"armature", &j->armature, NULL}, {"limit_stiffness", &j->limit_stiffness, lin},
      {"limit_damping", &j->limit_damping, NULL}, {"q0", &j->q0, pos}, {"qd0", &j->qd0, NULL},
  };
  for (xmlAttrPtr a = e->properties; a; a = a->next) {
    const char* k = (const char*)a->name;
    if (strcmp(k, "name") == 0) continue;
    size_t i = 0;
    for (; i < sizeof f / sizeof f[0]; i++)
      if (strcmp(k, f[i].key) == 0) break;
    if (i == sizeof f / sizeof f[0]) {
      fail_at(c, e, "unknown attribute '%s' (stiffness, rest, damping, armature, limit_stiffness, limit_damping, q0, qd0)", k);
      return -1;
    }
    if (num_attr(c, e, k, f[i].unit, 1, f[i].field) < 0) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- extensions

static void ext_root(Ctx* c, xmlNodePtr e) {
  sprRootDef r = *spr_spec_root(c->s);
  char* type = attr(e, "type");
  char* name = attr(e, "name");
  if (type) {
    int i = 0;
    for (; i < SPR__NROOT; i++)
      if (strcmp(type, spr__root_info[i].name) == 0) break;
    if (i == SPR__NROOT) {
      char known[128] = "";
      for (int k = 0; k < SPR__NROOT; k++)
        snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", k ? ", " : "", spr__root_info[k].name);
      fail_at(c, e, "root type '%s' is unknown (%s)", type, known);
    } else {
      r.type = (sprRootType)i;
    }
  }
  xmlFree(type);
  if (name) r.name = name;
  if (!c->failed && (vec_attr(c, e, "axis", 3, r.axis) < 0 || vec_attr(c, e, "xyz", 3, r.pos) < 0 ||
                     vec_attr(c, e, "rpy", 3, r.rpy) < 0)) {
    xmlFree(name);
    return;
  }
  static const int nq[5] = {0, 1, 2, 3, 7}, nv[5] = {0, 1, 2, 3, 6};
  if (!c->failed && nq[r.type] > 0 &&
      (vec_attr(c, e, "q0", nq[r.type], r.q0) < 0 || vec_attr(c, e, "qd0", nv[r.type], r.qd0) < 0)) {
    xmlFree(name);
    return;
  }
  if (!c->failed && spr_spec_set_root(c->s, &r) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
  xmlFree(name);
}

static void ext_joint(Ctx* c, xmlNodePtr e) {
  char* name = attr(e, "name");
  if (!name) {
    fail_at(c, e, "<sprung:joint> at robot level needs name=\"<joint>\"");
    return;
  }
  int j = spr_spec_find_joint(c->s, name);
  if (j == SPR_NONE)
    fail_at(c, e, "joint '%s' does not exist", name);
  else
    read_joint_ext(c, e, spr_spec_joint(c->s, j));
  xmlFree(name);
}

static void ext_options(Ctx* c, xmlNodePtr e) {
  sprOptions o = spr_spec_options(c->s);
  if (num_attr(c, e, "dt", "s", 0, &o.timestep) < 0 || vec_attr(c, e, "gravity", 3, o.gravity) < 0 ||
      num_attr(c, e, "rtol", NULL, 0, &o.rtol) < 0 || num_attr(c, e, "atol", NULL, 0, &o.atol) < 0)
    return;
  char* in = attr(e, "integrator");
  if (in) {
    if (spr_integrator_from_name(in, &o.integrator) != SPR_OK)
      fail_at(c, e, "integrator '%s' is unknown (" SPR_INTEGRATORS_LIST ")", in);
    xmlFree(in);
  }
  if (!c->failed && spr_spec_set_options(c->s, &o) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
}

static void ext_ground(Ctx* c, xmlNodePtr e) {
  sprGroundDef g = spr_ground_def_default();
  double slope = 0;
  int has_slope = num_attr(c, e, "slope", "rad", 0, &slope);
  if (has_slope < 0) return;
  if (has_slope) g = spr_ground_def_slope(slope);
  if (vec_attr(c, e, "normal", 3, g.normal) < 0 || num_attr(c, e, "height", "m", 0, &g.height) < 0) return;
  if (spr_spec_set_ground(c->s, &g) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
}

static void ext_contact(Ctx* c, xmlNodePtr e) {
  sprContactDef d = spr_contact_def_default();
  char* link = attr(e, "link");
  char* name = attr(e, "name");
  char* preset = attr(e, "preset");
  if (!link) {
    fail_at(c, e, "attribute 'link' is missing");
    goto done;
  }
  d.body = spr_spec_find_body(c->s, link);
  if (d.body == SPR_NONE) {
    fail_at(c, e, "link '%s' does not exist", link);
    goto done;
  }
  if (preset && spr_contact_preset(preset, &d.params) != SPR_OK) {
    fail_at(c, e, "contact preset '%s' is unknown (biobiped, standard_man)", preset);
    goto done;
  }
  if (vec_attr(c, e, "xyz", 3, d.pos) < 0 || num_attr(c, e, "radius", "m", 0, &d.radius) < 0) goto done;
  for (xmlAttrPtr a = e->properties; a && !c->failed; a = a->next) {
    const char* k = (const char*)a->name;
    if (!strcmp(k, "link") || !strcmp(k, "name") || !strcmp(k, "preset") || !strcmp(k, "xyz") || !strcmp(k, "radius"))
      continue;
    char* v = attr(e, k);
    char msg[256], conv[64];
    // stiffness-like values may be given in N/mm
    double x;
    const char* val = v;
    if ((!strcmp(k, "k") || !strcmp(k, "k_t")) && spr_parse_quantity(v, "N/m", &x, msg, sizeof msg) == SPR_OK) {
      snprintf(conv, sizeof conv, "%.17g", x);
      val = conv;
    }
    if (spr_contact_params_set(&d.params, k, val, msg, sizeof msg) != SPR_OK) fail_at(c, e, "%s", msg);
    xmlFree(v);
  }
  d.name = name;
  if (!c->failed && spr_spec_add_contact(c->s, &d) == SPR_NONE) fail_at(c, e, "%s", spr_spec_error(c->s));
done:
  xmlFree(link);
  xmlFree(name);
  xmlFree(preset);
}

static void ext_plugin(Ctx* c, xmlNodePtr e) {
  char* path = attr(e, "path");
  if (!path) {
    fail_at(c, e, "attribute 'path' is missing");
    return;
  }
  char full[2048];
  if (path[0] == '/')
    snprintf(full, sizeof full, "%s", path);
  else
    snprintf(full, sizeof full, "%s/%s", c->dir, path);
  char msg[512];
  if (spr_plugin_load(full, NULL, msg, sizeof msg) != SPR_OK) fail_at(c, e, "%s", msg);
  xmlFree(path);
}

static void ext_actuator(Ctx* c, xmlNodePtr e) {
  char* plugin = attr(e, "plugin");
  char* name = attr(e, "name");
  char* j1 = attr(e, "joint");
  char* j2 = attr(e, "joint2");
  int joints[2] = {SPR_NONE, SPR_NONE}, nj = 0, a = SPR_NONE;
  const sprActuatorPlugin* p = NULL;
  if (!plugin) {
    fail_at(c, e, "attribute 'plugin' is missing");
    goto done;
  }
  p = spr_plugin_find(plugin);
  if (!p) {
    fail_at(c, e, "plugin '%s' is unknown (see `sprung plugins`, or load it with <sprung:plugin path=...>)", plugin);
    goto done;
  }
  if (!j1) {
    fail_at(c, e, "attribute 'joint' is missing");
    goto done;
  }
  char* js[2] = {j1, j2};
  for (int k = 0; k < 2 && js[k]; k++) {
    joints[k] = spr_spec_find_joint(c->s, js[k]);
    if (joints[k] == SPR_NONE) {
      fail_at(c, e, "joint '%s' does not exist", js[k]);
      goto done;
    }
    nj++;
  }
  a = spr_spec_add_actuator(c->s, plugin, name, joints, nj);
  if (a == SPR_NONE) {
    fail_at(c, e, "%s", spr_spec_error(c->s));
    goto done;
  }
  for (xmlAttrPtr at = e->properties; at && !c->failed; at = at->next) {
    const char* k = (const char*)at->name;
    if (!strcmp(k, "plugin") || !strcmp(k, "name") || !strcmp(k, "joint") || !strcmp(k, "joint2")) continue;
    if (!strcmp(k, "table")) {
      char* v = attr(e, k);
      int cap = 64, n = 0;
      double* t = malloc((size_t)cap * sizeof(double));
      char* q = v;
      while (t) {
        char* end;
        double x = strtod(q, &end);
        if (end == q) break;
        if (n == cap) {
          double* nt = realloc(t, (size_t)(cap *= 2) * sizeof(double));
          if (!nt) { free(t); t = NULL; break; }
          t = nt;
        }
        t[n++] = x;
        q = end;
      }
      if (!t || spr_spec_set_actuator_table(c->s, a, t, n) != SPR_OK) fail_at(c, e, "table: %s", spr_spec_error(c->s));
      free(t);
      xmlFree(v);
      continue;
    }
    int pi = spr_plugin_param_index(p, k);
    if (pi < 0) {
      // let the spec produce the message listing the plugin's parameters
      spr_spec_set_actuator_param(c->s, a, k, 0);
      fail_at(c, e, "%s", spr_spec_error(c->s));
      break;
    }
    double v;
    if (num_attr(c, e, k, p->params[pi].unit, 1, &v) < 0) break;
    if (spr_spec_set_actuator_param(c->s, a, k, v) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
  }
done:
  xmlFree(plugin);
  xmlFree(name);
  xmlFree(j1);
  xmlFree(j2);
}

typedef void (*ExtFn)(Ctx*, xmlNodePtr);
static const struct { const char* name; ExtFn fn; } kExtensions[] = {
    {"root", ext_root}, {"joint", ext_joint}, {"options", ext_options}, {"ground", ext_ground},
    {"contact", ext_contact}, {"actuator", ext_actuator}, {"plugin", ext_plugin},
};

// ---------------------------------------------------------------- document

static sprSpec* build(Ctx* c, xmlDocPtr doc) {
  xmlNodePtr root = xmlDocGetRootElement(doc);
  if (!root || !is_elem(root, "robot")) {
    fail_at(c, root, "the document element must be <robot>");
    return NULL;
  }
  c->s = spr_spec_new();
  if (!c->s) {
    spr__err(c->err, c->errsz, "out of memory");
    return NULL;
  }
  char* rname = attr(root, "name");
  if (rname) spr_spec_set_name(c->s, rname);
  xmlFree(rname);

  // pass 1: links
  for (xmlNodePtr n = root->children; n && !c->failed; n = n->next)
    if (is_elem(n, "link")) read_link(c, n);
  if (!c->failed && spr_spec_body_count(c->s) == 0) fail_at(c, root, "the robot has no <link>");

  // pass 2: joints, resolved by link name; massless frame links are dropped
  int nj = 0;
  for (xmlNodePtr n = root->children; n; n = n->next)
    if (is_elem(n, "joint")) nj++;
  PendingJoint* pj = calloc((size_t)nj + 1, sizeof *pj);
  if (!pj) {
    spr_spec_free(c->s);
    spr__err(c->err, c->errsz, "out of memory");
    return NULL;
  }
  int k = 0;
  for (xmlNodePtr n = root->children; n && !c->failed; n = n->next)
    if (is_elem(n, "joint")) read_joint(c, n, &pj[k++]);
  sprSpec* s = c->s;
  int nb = spr_spec_body_count(s);
  int* massless = c->massless;
  int* has_parent = calloc((size_t)nb + 1, sizeof(int));
  int* has_child = calloc((size_t)nb + 1, sizeof(int));
  if (!has_parent || !has_child) fail_at(c, root, "out of memory");
  for (int i = 0; i < nj && !c->failed; i++) {
    int p = spr_spec_find_body(s, pj[i].parent), ch = spr_spec_find_body(s, pj[i].child);
    if (p == SPR_NONE) fail_at(c, pj[i].node, "parent link '%s' does not exist", pj[i].parent);
    else if (ch == SPR_NONE) fail_at(c, pj[i].node, "child link '%s' does not exist", pj[i].child);
    else {
      pj[i].def.parent = p;
      pj[i].def.child = ch;
      has_parent[ch] = 1;
      has_child[p] = 1;
    }
  }
  // a massless root named "world" welded to one link: that link becomes the root, fixed there
  int world = spr_spec_find_body(s, "world");
  int drop_world = -1;
  if (!c->failed && world != SPR_NONE && massless[world] && !has_parent[world]) {
    for (int i = 0; i < nj; i++)
      if (pj[i].def.parent == world) {
        if (pj[i].def.type != SPR_JOINT_FIXED) {
          fail_at(c, pj[i].node, "joint '%s' connects link 'world' with a %s joint; set the root joint with <sprung:root> instead",
                  pj[i].name, pj[i].def.type == SPR_JOINT_PRISMATIC ? "prismatic" : "revolute");
          break;
        }
        if (drop_world >= 0) {
          fail_at(c, pj[i].node, "link 'world' has more than one child");
          break;
        }
        drop_world = i;
      }
  }
  for (int i = 0; i < nj && !c->failed; i++) {
    if (i == drop_world) continue;
    int ch = pj[i].def.child;
    if (massless[ch]) {
      if (pj[i].def.type == SPR_JOINT_FIXED && !has_child[ch]) {
        pj[i].massless_child = 1;
        warn_at(c, pj[i].node, "link '%s' has no mass; it is a frame on fixed joint '%s' and is dropped", pj[i].child, pj[i].name);
        continue;
      }
      fail_at(c, pj[i].node, "link '%s' has no mass (inertial) but moves on joint '%s'", pj[i].child, pj[i].name);
    }
  }
  for (int b = 0; b < nb && !c->failed; b++)
    if (massless[b] && !has_parent[b] && !(b == world && drop_world >= 0))
      fail_at(c, root, "root link '%s' has no mass (inertial)", s->body[b].name);
  // rebuild the spec without the dropped links so body ids stay dense
  if (!c->failed) {
    int dropped = drop_world >= 0;
    for (int i = 0; i < nj; i++) dropped |= pj[i].massless_child;
    if (dropped) {
      sprSpec* s2 = spr_spec_new();
      int* map = calloc((size_t)nb + 1, sizeof(int));
      if (!s2 || !map) c->failed = 1;
      for (int b = 0; b < nb && !c->failed; b++) {
        map[b] = SPR_NONE;
        int drop = (b == world && drop_world >= 0);
        for (int i = 0; i < nj; i++)
          if (pj[i].massless_child && pj[i].def.child == b) drop = 1;
        if (drop) continue;
        map[b] = spr_spec_add_body(s2, &s->body[b]);
      }
      if (s->name) spr_spec_set_name(s2, s->name);
      spr_spec_free(s);
      c->s = s = s2;
      for (int i = 0; i < nj; i++) {
        if (pj[i].massless_child) continue;
        if (i == drop_world) {
          sprRootDef* r = spr_spec_root(s);
          v3_copy(r->pos, pj[i].def.pos);
          v3_copy(r->rpy, pj[i].def.rpy);
          pj[i].massless_child = 1; // consumed
          continue;
        }
        pj[i].def.parent = map[pj[i].def.parent];
        pj[i].def.child = map[pj[i].def.child];
      }
      free(map);
    }
  }
  for (int i = 0; i < nj && !c->failed; i++) {
    if (pj[i].massless_child) continue;
    pj[i].def.name = pj[i].name;
    if (spr_spec_add_joint(s, &pj[i].def) == SPR_NONE) fail_at(c, pj[i].node, "%s", spr_spec_error(s));
  }
  for (int i = 0; i < nj; i++) {
    xmlFree(pj[i].name);
    xmlFree(pj[i].parent);
    xmlFree(pj[i].child);
  }
  free(pj);
  free(has_parent);
  free(has_child);

  // pass 3: extensions (plugins first), then warn about unknown top-level elements
  for (int pass = 0; pass < 2 && !c->failed; pass++) {
    for (xmlNodePtr n = root->children; n && !c->failed; n = n->next) {
      if (n->type != XML_ELEMENT_NODE) continue;
      const char* en = ext_name(n);
      if (!en) {
        if (pass == 1 && !is_elem(n, "link") && !is_elem(n, "joint") && !in_list(kIgnoredTop, (const char*)n->name))
          warn_at(c, n, "unknown element <%s> ignored", (const char*)n->name);
        continue;
      }
      if ((pass == 0) != (strcmp(en, "plugin") == 0)) continue;
      size_t i = 0;
      for (; i < sizeof kExtensions / sizeof kExtensions[0]; i++)
        if (strcmp(en, kExtensions[i].name) == 0) break;
      if (i == sizeof kExtensions / sizeof kExtensions[0])
        warn_at(c, n, "unknown extension element <sprung:%s> ignored", en);
      else
        kExtensions[i].fn(c, n);
    }
  }
  if (c->failed) {
    spr_spec_free(c->s);
    c->s = NULL;
  }
  return c->s;
}

// keep the first libxml2 error: it names the real problem, later ones are consequences
typedef struct {
  int have;
  int line;
  char msg[512];
} FirstError;

static void first_error(void* user, xmlErrorPtr e) {
  FirstError* f = user;
  if (f->have || !e || e->level < XML_ERR_ERROR) return;
  f->have = 1;
  f->line = e->line;
  snprintf(f->msg, sizeof f->msg, "%s", e->message ? e->message : "not well-formed XML");
}

static sprSpec* parse(const char* buf, size_t len, const char* file, const char* dir, char* err, size_t errsz) {
  Ctx c;
  memset(&c, 0, sizeof c);
  c.file = file;
  c.err = err;
  c.errsz = errsz;
  snprintf(c.dir, sizeof c.dir, "%s", dir);
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (!ctxt) {
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  FirstError fe;
  memset(&fe, 0, sizeof fe);
  xmlSetStructuredErrorFunc(&fe, first_error); // libxml2 keeps this per thread
  xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, file, NULL,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOBLANKS);
  xmlSetStructuredErrorFunc(NULL, NULL);
  if (!doc) {
    if (!fe.have) {
      const xmlError* e = xmlCtxtGetLastError(ctxt);
      fe.line = e ? e->line : 0;
      snprintf(fe.msg, sizeof fe.msg, "%s", e && e->message ? e->message : "not well-formed XML");
    }
    size_t n = strlen(fe.msg);
    while (n > 0 && (fe.msg[n - 1] == '\n' || fe.msg[n - 1] == ' ')) fe.msg[--n] = 0;
    spr__err(err, errsz, "%s:%d: malformed XML: %s", file, fe.line, fe.msg);
    xmlFreeParserCtxt(ctxt);
    return NULL;
  }
  sprSpec* s = build(&c, doc);
  free(c.massless);
  xmlFreeDoc(doc);
  xmlFreeParserCtxt(ctxt);
  return s;
}

sprSpec* spr_urdf_parse(const char* xml, size_t len, const char* source, char* err, size_t errsz) {
  if (!xml) {
    spr__err(err, errsz, "no URDF text");
    return NULL;
  }
  return parse(xml, len, source ? source : "<string>", ".", err, errsz);
}

sprSpec* spr_urdf_load(const char* path, char* err, size_t errsz) {
  if (!path) {
    spr__err(err, errsz, "no URDF path");
    return NULL;
  }
  FILE* f = fopen(path, "rb");
  if (!f) {
    spr__err(err, errsz, "cannot open '%s': %s", path, strerror(errno));
    return NULL;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) {
    fclose(f);
    free(buf);
    spr__err(err, errsz, "cannot read '%s'", path);
    return NULL;
  }
  fclose(f);
  buf[n] = 0;
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", path);
  char* slash = strrchr(dir, '/');
  if (slash)
    *slash = 0;
  else
    snprintf(dir, sizeof dir, ".");
  sprSpec* s = parse(buf, (size_t)n, path, dir, err, errsz);
  free(buf);
  return s;
}
