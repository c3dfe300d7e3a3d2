/* sprung — engine/io/urdf.c: URDF into a spec, with libxml2.
 *
 * Pass 1 reads links, pass 2 joints, pass 3 the <sprung:*> extension elements (plugins first,
 * then the rest in document order), so an extension may refer to any link or joint. Every
 * error names the file, the line and the element. Extension elements are dispatched through
 * one table (kExtensions below): a new element is one function and one row. */
#include <errno.h>
#include <limits.h>
#include <libxml/parser.h>
#include <pthread.h>
#include <sys/stat.h>
#include <libxml/tree.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"
#include "sprung/units.h"
#include "urdf_geom.h"

#define SPRUNG_NS "https://sprung.dev/urdf"

// what the loader assumed, one kind per line of the summary (kAssumeText)
enum {
  A_XML_VERSION,
  A_ROOT_DROPPED,
  A_ROOT_FLOATING,
  A_ROOT_INERTIA,
  A_FUSED,
  A_FUSED_SINGULAR,
  A_MASSLESS_MOVING,
  A_FROZEN,
  A_ZERO_MASS_INERTIA,
  A_NO_LIMIT,
  A_FRICTION,
  A_MESH_INERTIA,
  A_MIMIC,
  A_COUNT
};
static const char* const kAssumeText[A_COUNT] = {
    ("an XML declaration with a version other than 1.x, or after white space, is skipped: the file is read as XML "
     "1.0, UTF-8"), // one element (parentheses: clang's -Wstring-concatenation)
    "a massless root link with one fixed child is dropped, the child is the root at the joint's origin",
    "a floating joint from the massless root makes the root floating (<sprung:root type=\"floating\">)",
    "the root is welded to the world, so its inertial has no effect and is not checked",
    "massless links on fixed joints are frames, fused into their parents",
    "links on fixed joints whose own inertia is singular are fused into their parents (the sum is checked)",
    "massless links on moving joints are massless bodies (the links below them carry the inertia)",
    "joints that move only massless links have no inertia and are frozen at 0 (made fixed)",
    "a link with mass 0 is massless whatever inertia it states",
    "revolute/prismatic joints without <limit> are unlimited",
    "joint dry friction (<dynamics friction>) is not modelled",
    "links without <inertial> take their collision meshes' mass properties",
    "<mimic> joints follow their leader exactly: q = multiplier * q_leader + offset",
};

typedef struct {
  int count, truncated;
  char names[320];
} Assumption;

typedef struct {
  int kind;     // sprMeshKind
  sprMesh mesh; // in the geometry's own frame (scale applied)
  double xyz[3], rpy[3];
  double rgba[4];
  int shape;      // <collision>: the shape as given (sprShape; ODE collides primitives as such)
  double size[3]; // its sizes (sprGeomDef.size)
} LinkMesh;

typedef struct {
  char* name;
  xmlNodePtr node;
  sprBodyDef def; // as read (mass 0: massless); def.name = name
  sprBodyDef acc; // with the links fused into it
  int has_inertial;
  int parent_joint;  // pending joint index, -1 for a root
  int body;          // link whose body this link is part of (itself unless fused or dropped)
  double R[9], p[3]; // this link's frame in that body's frame
  int sid;           // spec body id of body
  int nmesh;
  LinkMesh* mesh;
} Link;

typedef struct {
  xmlNodePtr node;
  char* name;
  char* parent;
  char* child;
  sprJointDef def;
  int pl, cl;   // parent and child link index
  int floating; // URDF type "floating"
  int skip;     // consumed: fused, or the dropped root's joint
  int frozen;   // moves only massless links: made fixed
  char* mimic;  // leader joint name, or NULL
  double mimic_mult, mimic_offset;
} PendingJoint;

typedef struct {
  const char* file; // for messages
  int is_file;      // file names a file on disk (spr_urdf_load), not a string's label
  char dir[4096];   // directory of the file, for relative plugin and mesh paths (a longer path is refused)
  sprSpec* s;
  char* err;
  size_t errsz;
  int failed;
  sprUrdfOptions opt;
  double density; // kg/m^3 for mesh inertials, 0 = off
  int fix_inertia;
  int root_fixed; // no <sprung:root>, or one of type fixed
  int has_root_ext;
  int contact_skipped; // <sprung:contact> elements ignored under SPR_URDF_CONTACT_NONE
  xmlNodePtr robot;
  Link* link;
  int nlink, caplink;
  int nignored[16];
  int nmissing; // mesh files not found
  Assumption assumed[A_COUNT];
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

static int in_list(const char* const* list, const char* s);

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

// an attribute not in the NULL-terminated list is a typo: fail naming it (type_="slider" must
// not silently give a fixed root)
static int known_attrs(Ctx* c, xmlNodePtr e, const char* const* names) {
  for (xmlAttrPtr a = e->properties; a; a = a->next) {
    if (a->ns) continue; // namespaced attributes (xmlns, other tools) are not ours
    if (!in_list(names, (const char*)a->name)) {
      char list[256] = "";
      for (int i = 0; names[i]; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", names[i]);
      fail_at(c, e, "unknown attribute '%s' (%s)", (const char*)a->name, list);
      return -1;
    }
  }
  return 0;
}

static int read_origin(Ctx* c, xmlNodePtr parent, double* xyz, double* rpy) {
  xmlNodePtr o = child(parent, "origin");
  if (!o) return 0;
  if (vec_attr(c, o, "xyz", 3, xyz) < 0 || vec_attr(c, o, "rpy", 3, rpy) < 0) return -1;
  return 0;
}

// ---------------------------------------------------------------- links and joints

// known elements with no effect on the dynamics: counted, reported in one line (kIgnored order)
static const char* const kIgnored[] = {"visual",
                                       "collision",
                                       "transmission",
                                       "gazebo",
                                       "contact",
                                       "material",
                                       "self_collision_checking",
                                       "calibration",
                                       "safety_controller",
                                       NULL};
static const char* const kIgnoredLinkChildren[] = {"visual", "collision", "self_collision_checking", "contact", NULL};
static const char* const kIgnoredJointChildren[] = {"calibration", "safety_controller", NULL};
static const char* const kIgnoredTop[] = {"material", "transmission", "gazebo", NULL};

static int in_list(const char* const* list, const char* s) {
  for (int i = 0; list[i]; i++)
    if (strcmp(list[i], s) == 0) return 1;
  return 0;
}

static void count_ignored(Ctx* c, const char* tag) {
  for (int i = 0; kIgnored[i]; i++)
    if (strcmp(kIgnored[i], tag) == 0) c->nignored[i]++;
}

// an assumption of one kind, printed once with every link or joint it applies to
static void assume(Ctx* c, int kind, const char* name) {
  Assumption* a = &c->assumed[kind];
  a->count++;
  size_t n = strlen(a->names);
  if (n + strlen(name) + 8 < sizeof a->names)
    snprintf(a->names + n, sizeof a->names - n, "%s'%s'", n ? ", " : "", name);
  else if (!a->truncated && n + 6 < sizeof a->names) {
    snprintf(a->names + n, sizeof a->names - n, ", ...");
    a->truncated = 1;
  }
}

static Link* find_link(Ctx* c, const char* name) {
  for (int i = 0; i < c->nlink; i++)
    if (strcmp(c->link[i].name, name) == 0) return &c->link[i];
  return NULL;
}

// <material> colour: inline <color rgba>, or a robot-level <material name> of that name
static void material_rgba(Ctx* c, xmlNodePtr vis, double rgba[4]) {
  xmlNodePtr mat = child(vis, "material");
  if (!mat) return;
  xmlNodePtr col = child(mat, "color");
  if (!col && c->robot) {
    char* nm = attr(mat, "name");
    for (xmlNodePtr k = c->robot->children; nm && k && !col; k = k->next) {
      if (!is_elem(k, "material")) continue;
      char* n2 = attr(k, "name");
      if (n2 && strcmp(n2, nm) == 0) col = child(k, "color");
      xmlFree(n2);
    }
    xmlFree(nm);
  }
  if (!col) return;
  double v[4];
  char* s = attr(col, "rgba");
  if (s && sscanf(s, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4) memcpy(rgba, v, sizeof v);
  xmlFree(s);
}

static int add_link_mesh(Ctx* c, Link* L, int kind, sprMesh* mesh, const double xyz[3], const double rpy[3],
                         const double rgba[4]) {
  LinkMesh* nm = realloc(L->mesh, (size_t)(L->nmesh + 1) * sizeof *nm);
  if (!nm) {
    spr_mesh_free(mesh);
    return -1;
  }
  L->mesh = nm;
  LinkMesh* lm = &L->mesh[L->nmesh++];
  lm->kind = kind;
  lm->mesh = *mesh; // owned now
  v3_copy(lm->xyz, xyz);
  v3_copy(lm->rpy, rpy);
  memcpy(lm->rgba, rgba, sizeof lm->rgba);
  return 0;
}

// A link's mesh file, its sub-resources (a glTF's .bin, an OBJ's .mtl) confined to the folders
// the loader searched: the URDF's, the package folder the mesh was found in, package_path's
// entries (and the mesh's own, always); each file it reads goes into the spec's file list.
static sprStatus load_link_mesh(Ctx* c, const char* uri, const char* path, const double scale[3], sprMesh* mesh,
                                char* msg, size_t msgsz) {
  enum { MAXR = 32 };
  const char* roots[MAXR];
  char store[MAXR][1024];
  int n = 0;
  if (c->dir[0]) roots[n++] = c->dir;
  if (strncmp(uri, "package://", 10) == 0) {
    const char* rest = strchr(uri + 10, '/'); // package://NAME/REST was found as ROOT/REST
    size_t lp = strlen(path), lr = rest ? strlen(rest) : 0;
    if (rest && lr < lp && strcmp(path + lp - lr, rest) == 0 && lp - lr < sizeof store[0]) {
      memcpy(store[n], path, lp - lr);
      store[n][lp - lr] = 0;
      roots[n] = store[n];
      n++;
    }
  }
  for (const char* p = c->opt.package_path; p && *p && n < MAXR;) {
    const char* e = strchr(p, ':');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    if (len > 0 && len < sizeof store[0]) {
      memcpy(store[n], p, len);
      store[n][len] = 0;
      roots[n] = store[n];
      n++;
    }
    if (!e) break;
    p = e + 1;
  }
  sprMeshOptions mo = spr_mesh_options_default();
  mo.roots = roots;
  mo.nroots = n;
  mo.spec = c->s;
  return spr_mesh_load_opt(path, scale, &mo, mesh, msg, msgsz);
}

// one <visual> or <collision>: its geometry as a triangle set; a missing file is a warning
static void read_geometry(Ctx* c, Link* L, xmlNodePtr g, int kind) {
  const char* tag = kind == SPR_MESH_VISUAL ? "visual" : "collision";
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0}, rgba[4] = {0.7, 0.7, 0.7, 1};
  xmlNodePtr geo = child(g, "geometry");
  if (c->opt.no_meshes || !geo) {
    c->nignored[kind]++; // kIgnored lists visual, collision first
    return;
  }
  if (read_origin(c, g, xyz, rpy)) return;
  if (kind == SPR_MESH_VISUAL) material_rgba(c, g, rgba);
  sprMesh mesh;
  memset(&mesh, 0, sizeof mesh);
  int ok = 0, shape = SPR_SHAPE_MESH;
  double size[3] = {0, 0, 0};
  xmlNodePtr s;
  if ((s = child(geo, "mesh"))) {
    char* fn = attr(s, "filename");
    double scale[3] = {1, 1, 1};
    if (vec_attr(c, s, "scale", 3, scale) < 0) {
      xmlFree(fn);
      return;
    }
    char path[4096], searched[1024], msg[512];
    if (!fn || !fn[0]) {
      warn_at(c, s, "link '%s': <%s> <mesh> has no filename; ignored", L->name, tag);
    } else if (!spr__urdf_resolve(fn, c->dir, c->opt.package_path, path, sizeof path, searched, sizeof searched)) {
      c->nmissing++;
      if (c->nmissing <= 3)
        warn_at(c, s, "link '%s': mesh '%s' not found (searched %s); the model runs without it", L->name, fn, searched);
    } else if (spr_spec_add_file(c->s, path) != SPR_OK) {
      fail_at(c, s, "out of memory");
    } else if (load_link_mesh(c, fn, path, scale, &mesh, msg, sizeof msg) != SPR_OK) {
      warn_at(c, s, "link '%s': %s; the model runs without it", L->name, msg);
    } else {
      ok = 1;
    }
    xmlFree(fn);
  } else if ((s = child(geo, "box"))) {
    if (vec_attr(c, s, "size", 3, size) <= 0) {
      if (!c->failed) fail_at(c, s, "link '%s': <box> needs size=\"x y z\"", L->name);
      return;
    }
    shape = SPR_SHAPE_BOX;
    ok = spr__mesh_box(size, &mesh) == 0;
  } else if ((s = child(geo, "cylinder")) || (s = child(geo, "capsule"))) { // a capsule is drawn as its cylinder
    double r = 0, len = 0;
    if (num_attr(c, s, "radius", "m", 1, &r) < 0 || num_attr(c, s, "length", "m", 1, &len) < 0) return;
    shape = !strcmp((const char*)s->name, "capsule") ? SPR_SHAPE_CAPSULE : SPR_SHAPE_CYLINDER;
    size[0] = r;
    size[1] = len;
    ok = r > 0 && len > 0 && spr__mesh_cylinder(r, len, 24, &mesh) == 0;
  } else if ((s = child(geo, "sphere"))) {
    double r = 0;
    if (num_attr(c, s, "radius", "m", 1, &r) < 0) return;
    shape = SPR_SHAPE_SPHERE;
    size[0] = r;
    ok = r > 0 && spr__mesh_sphere(r, 12, 24, &mesh) == 0;
  }
  if (!ok && kind == SPR_MESH_COLLISION && shape != SPR_SHAPE_MESH && L) {
    // a primitive with a bad size: kept as a shape, refused (naming the link) if it is used
    memset(&mesh, 0, sizeof mesh);
    ok = 1;
  }
  if (!ok) {
    c->nignored[kind]++; // kIgnored lists visual, collision first
    return;
  }
  if (add_link_mesh(c, L, kind, &mesh, xyz, rpy, rgba)) {
    fail_at(c, g, "out of memory");
    return;
  }
  L->mesh[L->nmesh - 1].shape = shape;
  v3_copy(L->mesh[L->nmesh - 1].size, size);
}

// mass properties of a link without <inertial> from its closed collision meshes (opt-in)
static void inertial_from_meshes(Ctx* c, Link* L) {
  double M = 0, mc[3] = {0, 0, 0}, J[9] = {0}; // J: second moment about the link origin
  int used = 0;
  for (int i = 0; i < L->nmesh; i++) {
    const LinkMesh* lm = &L->mesh[i];
    if (lm->kind != SPR_MESH_COLLISION) continue;
    double m, com[3], I[9], R[9];
    char err[SPR_ERROR_SIZE];
    if (spr_mesh_mass_properties(&lm->mesh, c->density, &m, com, I, err, sizeof err) != SPR_OK) {
      warn_at(c, L->node, "link '%s': no inertia from its collision mesh %d: %s", L->name, i, err);
      return;
    }
    // to the link frame: com' = R com + p, I' = R I R^T; accumulate about the origin
    m3_from_rpy(R, lm->rpy);
    double cw[3], T[9], Iw[9];
    m3_mulv(cw, R, com);
    v3_add(cw, cw, lm->xyz);
    m3_mul(T, R, I);
    m3_mult(Iw, T, R);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) J[3 * a + b] += Iw[3 * a + b] + m * ((a == b ? v3_dot(cw, cw) : 0) - cw[a] * cw[b]);
    v3_addscl(mc, cw, m);
    M += m;
    used++;
  }
  if (!used) return;
  double com[3];
  v3_scale(com, mc, 1.0 / M);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) J[3 * a + b] -= M * ((a == b ? v3_dot(com, com) : 0) - com[a] * com[b]);
  L->def.mass = M;
  v3_copy(L->def.com, com);
  L->def.inertia[0] = J[0];
  L->def.inertia[1] = J[4];
  L->def.inertia[2] = J[8];
  L->def.inertia[3] = J[1];
  L->def.inertia[4] = J[2];
  L->def.inertia[5] = J[5];
  L->has_inertial = 1;
  char line[160];
  snprintf(line, sizeof line, "%s (%.6g kg)", L->name, M);
  assume(c, A_MESH_INERTIA, line);
}

static void read_link(Ctx* c, xmlNodePtr n) {
  char* name = attr(n, "name");
  if (!name || !name[0]) {
    fail_at(c, n, "link has no name");
    xmlFree(name);
    return;
  }
  if (find_link(c, name)) {
    fail_at(c, n, "link name '%s' is used twice", name);
    xmlFree(name);
    return;
  }
  if (c->nlink == c->caplink) {
    int cap = c->caplink ? 2 * c->caplink : 16;
    Link* nl = realloc(c->link, (size_t)cap * sizeof *nl);
    if (!nl) {
      fail_at(c, n, "out of memory");
      xmlFree(name);
      return;
    }
    c->link = nl;
    c->caplink = cap;
  }
  Link* L = &c->link[c->nlink++];
  memset(L, 0, sizeof *L);
  L->name = name;
  L->node = n;
  L->parent_joint = -1;
  L->def = spr_body_def_default();
  L->def.name = name;
  L->def.mass = 0;
  memset(L->def.inertia, 0, sizeof L->def.inertia);
  for (xmlNodePtr k = n->children; k && !c->failed; k = k->next) {
    if (k->type != XML_ELEMENT_NODE || ext_name(k)) continue;
    const char* tag = (const char*)k->name;
    if (strcmp(tag, "inertial") == 0) {
      double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
      if (read_origin(c, k, xyz, rpy)) break;
      xmlNodePtr mass = child(k, "mass");
      xmlNodePtr in = child(k, "inertia");
      if (!mass) {
        fail_at(c, k, "inertial has no <mass>");
        break;
      }
      if (!in) {
        fail_at(c, k, "inertial has no <inertia>");
        break;
      }
      if (num_attr(c, mass, "value", "kg", 1, &L->def.mass) < 0) break;
      if (!(L->def.mass >= 0) || !isfinite(L->def.mass)) {
        fail_at(c, mass, "link '%s': mass must be positive and finite (got %g kg; 0 makes the link a massless frame)",
                name, L->def.mass);
        break;
      }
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
      L->def.inertia[0] = B[0];
      L->def.inertia[1] = B[4];
      L->def.inertia[2] = B[8];
      L->def.inertia[3] = B[1];
      L->def.inertia[4] = B[2];
      L->def.inertia[5] = B[5];
      v3_copy(L->def.com, xyz);
      L->has_inertial = 1;
      if (L->def.mass == 0) {
        // no mass: a frame, whatever inertia it states
        if (L->def.inertia[0] != 0 || L->def.inertia[1] != 0 || L->def.inertia[2] != 0)
          assume(c, A_ZERO_MASS_INERTIA, name);
        memset(L->def.inertia, 0, sizeof L->def.inertia);
        v3_set(L->def.com, 0, 0, 0);
      }
    } else if (strcmp(tag, "visual") == 0 || strcmp(tag, "collision") == 0) {
      read_geometry(c, L, k, tag[0] == 'v' ? SPR_MESH_VISUAL : SPR_MESH_COLLISION);
    } else if (in_list(kIgnoredLinkChildren, tag)) {
      count_ignored(c, tag);
    } else {
      warn_at(c, k, "link '%s': unknown element <%s> ignored", name, tag);
    }
  }
  if (!c->failed && !L->has_inertial && c->density > 0) inertial_from_meshes(c, L);
}

static int read_joint_ext(Ctx* c, xmlNodePtr e, sprJointDef* j);

static void read_mimic(Ctx* c, xmlNodePtr k, PendingJoint* pj) {
  char* leader = attr(k, "joint");
  if (!leader || !leader[0]) {
    fail_at(c, k, "joint '%s': <mimic> needs joint=\"<leader joint>\"", pj->name);
    xmlFree(leader);
    return;
  }
  pj->mimic = leader;
  pj->mimic_mult = 1;
  pj->mimic_offset = 0;
  const char* u = pj->def.type == SPR_JOINT_PRISMATIC ? "m" : "rad";
  if (num_attr(c, k, "multiplier", NULL, 0, &pj->mimic_mult) < 0) return;
  num_attr(c, k, "offset", u, 0, &pj->mimic_offset);
}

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
  } else if (strcmp(type, "floating") == 0) {
    j->type = SPR_JOINT_FIXED;
    pj->floating = 1; // allowed from a massless root only (resolved with the tree)
  } else if (strcmp(type, "spherical") == 0 || strcmp(type, "ball") == 0) {
    fail_at(c, n,
            "joint '%s' is %s: sprung's joints have one coordinate each, and a ball joint needs a "
            "quaternion; replace it with three revolute joints (axes x, y, z) through two massless links, "
            "or with a fixed joint",
            pj->name, type);
    xmlFree(type);
    return;
  } else if (strcmp(type, "planar") == 0) {
    fail_at(c, n,
            "joint '%s' is planar: replace it with two prismatic and one revolute joint through two massless "
            "links (or, for the root, use <sprung:root type=\"planar_xz_pitch\">)",
            pj->name);
    xmlFree(type);
    return;
  } else {
    fail_at(c, n,
            "joint type '%s' is not supported (revolute, continuous, prismatic, fixed, floating from the root; "
            "the root joint can also be set with <sprung:root>)",
            type);
    xmlFree(type);
    return;
  }
  int needs_limit = j->limited;
  xmlFree(type);
  j->axis[0] = 1;
  j->axis[1] = 0;
  j->axis[2] = 0; // URDF default axis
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
      // a fixed joint's axis means nothing: any value (zero too) is accepted
      if (j->type != SPR_JOINT_FIXED && v3_norm(j->axis) < 1e-12) {
        fail_at(c, k, "joint '%s': axis is zero (give the direction of motion, e.g. xyz=\"0 0 1\")", pj->name);
        return;
      }
    } else if (strcmp(tag, "limit") == 0) {
      if (needs_limit) {
        const char* u = j->type == SPR_JOINT_PRISMATIC ? "m" : "rad";
        if (num_attr(c, k, "lower", u, 0, &j->lower) < 0 || num_attr(c, k, "upper", u, 0, &j->upper) < 0) return;
        if (j->lower > j->upper) {
          if (c->opt.strict) {
            fail_at(c, k,
                    "joint '%s': lower limit %g is above upper limit %g (refused under strict; without it the "
                    "limits are swapped)",
                    pj->name, j->lower, j->upper);
            return;
          }
          warn_at(c, k,
                  "joint '%s': lower limit %g is above upper limit %g: repaired (rule: swap the limits) to "
                  "[%g, %g]",
                  pj->name, j->lower, j->upper, j->upper, j->lower);
          double t = j->lower;
          j->lower = j->upper;
          j->upper = t;
        }
        if (j->lower == 0 && j->upper == 0) j->limited = 0; // URDF: no range given
        needs_limit = 0;
      }
    } else if (strcmp(tag, "dynamics") == 0) {
      if (num_attr(c, k, "damping", "", 0, &j->damping) < 0) return;
      double fr = 0;
      if (num_attr(c, k, "friction", "", 0, &fr) < 0) return;
      if (fr != 0) assume(c, A_FRICTION, pj->name);
    } else if (strcmp(tag, "mimic") == 0) {
      if (j->type != SPR_JOINT_FIXED) read_mimic(c, k, pj);
    } else if (strcmp(tag, "parent") == 0 || strcmp(tag, "child") == 0 || strcmp(tag, "origin") == 0) {
    } else if (in_list(kIgnoredJointChildren, tag)) {
      count_ignored(c, tag);
    } else {
      warn_at(c, k, "joint '%s': unknown element <%s> ignored", pj->name, tag);
    }
  }
  if (!c->failed && needs_limit) {
    // URDF requires <limit> here; without one the joint is free, as other loaders read it
    j->limited = 0;
    assume(c, A_NO_LIMIT, pj->name);
  }
}
static int read_joint_ext(Ctx* c, xmlNodePtr e, sprJointDef* j) {
  const char* lin = j->type == SPR_JOINT_PRISMATIC ? "N/m" : "N*m/rad";
  const char* pos = j->type == SPR_JOINT_PRISMATIC ? "m" : "rad";
  const char* vel = j->type == SPR_JOINT_PRISMATIC ? "m/s" : "rad/s";
  const char* arm = j->type == SPR_JOINT_PRISMATIC ? "kg" : "kg*m^2";
  // damping (N m s/rad or N s/m) has no unit in the list: a plain number
  struct {
    const char* key;
    double* field;
    const char* unit;
  } f[] = {
      {"stiffness", &j->stiffness, lin},
      {"rest", &j->rest, pos},
      {"damping", &j->damping, ""},
      {"armature", &j->armature, arm},
      {"limit_stiffness", &j->limit_stiffness, lin},
      {"limit_damping", &j->limit_damping, ""},
      {"q0", &j->q0, pos},
      {"qd0", &j->qd0, vel},
  };
  for (xmlAttrPtr a = e->properties; a; a = a->next) {
    const char* k = (const char*)a->name;
    if (strcmp(k, "name") == 0) continue;
    size_t i = 0;
    for (; i < sizeof f / sizeof f[0]; i++)
      if (strcmp(k, f[i].key) == 0) break;
    if (i == sizeof f / sizeof f[0]) {
      fail_at(c, e,
              "unknown attribute '%s' (stiffness, rest, damping, armature, limit_stiffness, limit_damping, q0, qd0)",
              k);
      return -1;
    }
    if (num_attr(c, e, k, f[i].unit, 1, f[i].field) < 0) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- extensions

static void ext_root(Ctx* c, xmlNodePtr e) {
  static const char* const attrs[] = {"type", "name", "axis", "xyz", "rpy", "q0", "qd0", NULL};
  if (known_attrs(c, e, attrs)) return;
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
  char msg[256];
  if (j == SPR_NONE)
    fail_at(c, e, "joint '%s' does not exist", name);
  else if (read_joint_ext(c, e, spr_spec_joint(c->s, j)) == 0 &&
           spr__check_joint(spr_spec_joint(c->s, j), spr_spec_body_count(c->s), msg, sizeof msg))
    fail_at(c, e, "%s", msg); // the joint was checked when added; these values were not
  xmlFree(name);
}

static void ext_options(Ctx* c, xmlNodePtr e) {
  static const char* const known[] = {"dt",      "integrator",  "backend",      "rtol", "atol",
                                      "gravity", "fix_inertia", "mesh_density", NULL};
  // (fix_inertia and mesh_density are read by prescan())
  if (known_attrs(c, e, known)) return;
  sprOptions o = spr_spec_options(c->s);
  if (num_attr(c, e, "dt", "s", 0, &o.timestep) < 0 || vec_attr(c, e, "gravity", 3, o.gravity) < 0 ||
      num_attr(c, e, "rtol", "", 0, &o.rtol) < 0 || num_attr(c, e, "atol", "", 0, &o.atol) < 0)
    return;
  char* in = attr(e, "integrator");
  if (in) {
    if (spr_integrator_from_name(in, &o.integrator) != SPR_OK)
      fail_at(c, e, "integrator '%s' is unknown (" SPR_INTEGRATORS_LIST ")", in);
    xmlFree(in);
  }
  char* bk = attr(e, "backend");
  if (bk) {
    if (spr_backend_from_name(bk, &o.backend) != SPR_OK)
      fail_at(c, e, "backend '%s' is unknown (" SPR_BACKENDS_LIST ")", bk);
    xmlFree(bk);
  }
  if (!c->failed && spr_spec_set_options(c->s, &o) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
}

// <sprung:ground> without type: the ground plane (slope, normal, height); with type: a terrain
// element (spr_terrain_def_set's keys; files beside the URDF); type="none": no ground plane
static void ext_ground(Ctx* c, xmlNodePtr e) {
  char* type = attr(e, "type");
  if (type) {
    if (!strcmp(type, "none")) {
      spr_spec_set_ground_plane(c->s, 0);
      xmlFree(type);
      return;
    }
    sprGeomDef g = spr_geom_def_default();
    char msg[512], full[sizeof c->dir + 4096];
    char* vals[32];
    int nv = 0;
    for (xmlAttrPtr a = e->properties; a && !c->failed && nv < 32; a = a->next) {
      const char* k = (const char*)a->name;
      char* v = vals[nv++] = attr(e, k);
      if (!strcmp(k, "file") && v[0] != '/') {
        if (snprintf(full, sizeof full, "%s/%s", c->dir, v) >= (int)sizeof full) {
          fail_at(c, e, "<sprung:ground> file: the path is longer than %zu bytes", sizeof full - 1);
          break;
        }
        v = full;
      }
      if (spr_terrain_def_set(&g, k, v, msg, sizeof msg) != SPR_OK) fail_at(c, e, "%s", msg);
    }
    if (!c->failed && spr_spec_add_terrain(c->s, &g) == SPR_NONE) fail_at(c, e, "%s", spr_spec_error(c->s));
    for (int i = 0; i < nv; i++) xmlFree(vals[i]);
    xmlFree(type);
    return;
  }
  static const char* const known[] = {"slope", "normal", "height", NULL};
  if (known_attrs(c, e, known)) return;
  sprGroundDef g = spr_ground_def_default();
  double slope = 0;
  int has_slope = num_attr(c, e, "slope", "rad", 0, &slope);
  if (has_slope < 0) return;
  if (has_slope) g = spr_ground_def_slope(slope);
  if (vec_attr(c, e, "normal", 3, g.normal) < 0 || num_attr(c, e, "height", "m", 0, &g.height) < 0) return;
  if (spr_spec_set_ground(c->s, &g) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
}

static void ext_contact(Ctx* c, xmlNodePtr e) {
  if (c->opt.contact == SPR_URDF_CONTACT_NONE) {
    c->contact_skipped++;
    return;
  }
  sprContactDef d = spr_contact_def_default();
  char* link = attr(e, "link");
  char* name = attr(e, "name");
  char* preset = attr(e, "preset");
  char* geometry = attr(e, "geometry");
  if (!link) {
    fail_at(c, e, "attribute 'link' is missing");
    goto done;
  }
  Link* L = find_link(c, link);
  if (!L) {
    fail_at(c, e, "link '%s' does not exist", link);
    goto done;
  }
  d.body = L->sid;
  if (preset && spr_contact_preset(preset, &d.params) != SPR_OK) {
    char names[256] = "";
    size_t len = 0;
    for (int i = 0, n = spr_contact_preset_count(); i < n && len < sizeof names; i++)
      len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "", spr_contact_preset_name(i));
    if (names[0])
      fail_at(c, e, "contact preset '%s' is unknown (registered: %s)", preset, names);
    else
      fail_at(c, e,
              "contact preset '%s' is unknown: no presets are registered (a program using libsprung_models "
              "calls spr_models_register() first)",
              preset);
    goto done;
  }
  if (vec_attr(c, e, "xyz", 3, d.pos) < 0 || num_attr(c, e, "radius", "m", 0, &d.radius) < 0) goto done;
  {
    // a link fused into another body (a frame) places the point in that body
    double pb[3];
    m3_mulv(pb, L->R, d.pos);
    v3_add(d.pos, pb, L->p);
  }
  for (xmlAttrPtr a = e->properties; a && !c->failed; a = a->next) {
    const char* k = (const char*)a->name;
    if (!strcmp(k, "link") || !strcmp(k, "name") || !strcmp(k, "preset") || !strcmp(k, "xyz") || !strcmp(k, "radius") ||
        !strcmp(k, "geometry"))
      continue;
    char* v = attr(e, k);
    char msg[256];
    // unknown keys are refused by name; stiffness-like values may be given in N/mm
    if (spr_contact_params_set(&d.params, k, v, msg, sizeof msg) != SPR_OK) fail_at(c, e, "%s", msg);
    xmlFree(v);
  }
  d.name = name;
  if (geometry) {
    // the <collision> shapes of the link's body become geoms with these laws
    if (strcmp(geometry, "collision") != 0)
      fail_at(c, e, "geometry='%s' is unknown (collision: use the link's <collision> shapes)", geometry);
    else if (!c->failed && spr_spec_use_collision(c->s, d.body, &d.params) < 0)
      fail_at(c, e, "%s", spr_spec_error(c->s));
  } else if (!c->failed && spr_spec_add_contact(c->s, &d) == SPR_NONE) {
    fail_at(c, e, "%s", spr_spec_error(c->s));
  }
done:
  xmlFree(link);
  xmlFree(name);
  xmlFree(preset);
  xmlFree(geometry);
}

// <sprung:self_collision link1="a" link2="b"/>: the two links' geoms collide
static void ext_self_collision(Ctx* c, xmlNodePtr e) {
  char* a = attr(e, "link1");
  char* b = attr(e, "link2");
  Link* la = a ? find_link(c, a) : NULL;
  Link* lb = b ? find_link(c, b) : NULL;
  if (!a || !b)
    fail_at(c, e, "attributes 'link1' and 'link2' are required");
  else if (!la || !lb)
    fail_at(c, e, "link '%s' does not exist", !la ? a : b);
  else if (spr_spec_self_collision(c->s, la->sid, lb->sid) != SPR_OK)
    fail_at(c, e, "%s", spr_spec_error(c->s));
  xmlFree(a);
  xmlFree(b);
}

// <sprung:collision capacity="256" match_distance="1cm" point_reach="5cm"/>: geometry options
static void ext_collision(Ctx* c, xmlNodePtr e) {
  sprGeomOptions o = spr_spec_geom_options(c->s);
  double cap = o.capacity;
  if (num_attr(c, e, "capacity", NULL, 0, &cap) < 0 ||
      num_attr(c, e, "match_distance", "m", 0, &o.match_distance) < 0 ||
      num_attr(c, e, "point_reach", "m", 0, &o.point_reach) < 0)
    return;
  if (cap != floor(cap) || cap < 0 || cap > 1e7) {
    fail_at(c, e, "capacity must be a whole number of contacts, >= 0 (got %g)", cap);
    return;
  }
  o.capacity = (int)cap;
  if (spr_spec_set_geom_options(c->s, &o) != SPR_OK) fail_at(c, e, "%s", spr_spec_error(c->s));
}

static void ext_plugin(Ctx* c, xmlNodePtr e) {
  static const char* const known[] = {"path", NULL};
  if (known_attrs(c, e, known)) return;
  char* path = attr(e, "path");
  if (!path) {
    fail_at(c, e, "attribute 'path' is missing");
    return;
  }
  // loading a shared object runs its constructors before any check: only when the caller allows it
  if (!c->opt.allow_plugins) {
    fail_at(c, e,
            "the model wants to load code from '%s'; plugins in model files are refused unless allowed "
            "(sprung --allow-plugins, or allow_plugins in the sprUrdfOptions of spr_urdf_load_opt)",
            path);
    xmlFree(path);
    return;
  }
  char full[sizeof c->dir + 4096];
  if (snprintf(full, sizeof full, "%s%s%s", path[0] == '/' ? "" : c->dir, path[0] == '/' ? "" : "/", path) >=
      (int)sizeof full) {
    fail_at(c, e, "<sprung:plugin> file: the path is longer than %zu bytes", sizeof full - 1);
    xmlFree(path);
    return;
  }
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
        while (*q == ' ' || *q == '\t' || *q == '\n' || *q == '\r' || *q == ',') q++;
        if (!*q) break;
        char* end;
        double x = strtod(q, &end);
        if (end == q || !isfinite(x) ||
            (*end && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r' && *end != ',')) {
          fail_at(c, e, "attribute table: entry %d '%.32s' is not a finite number", n + 1, q);
          break;
        }
        if (n == cap) {
          double* nt = realloc(t, (size_t)(cap *= 2) * sizeof(double));
          if (!nt) {
            free(t);
            t = NULL;
            break;
          }
          t = nt;
        }
        t[n++] = x;
        q = end;
      }
      if (!c->failed && (!t || spr_spec_set_actuator_table(c->s, a, t, n) != SPR_OK))
        fail_at(c, e, "table: %s", spr_spec_error(c->s));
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
static const struct {
  const char* name;
  ExtFn fn;
} kExtensions[] = {
    {"root", ext_root},           {"joint", ext_joint},
    {"options", ext_options},     {"ground", ext_ground},
    {"contact", ext_contact},     {"actuator", ext_actuator},
    {"plugin", ext_plugin},       {"self_collision", ext_self_collision},
    {"collision", ext_collision},
};

// ---------------------------------------------------------------- the tree: frames, fusion, roots

// URDF roll-pitch-yaw of R = Rz(y) Ry(p) Rx(r) (inverse of m3_from_rpy)
static void rpy_of(const double* R, double* rpy) {
  double sp = -R[6];
  if (sp > 1) sp = 1;
  if (sp < -1) sp = -1;
  rpy[1] = asin(sp);
  if (fabs(sp) < 1 - 1e-12) {
    rpy[0] = atan2(R[7], R[8]);
    rpy[2] = atan2(R[3], R[0]);
  } else { // gimbal lock: put the whole rotation about z into yaw
    rpy[0] = 0;
    rpy[2] = atan2(-R[1], R[4]);
  }
}

// (R, p) = (Ra, pa) * (Rb, pb)
static void compose(const double* Ra, const double* pa, const double* Rb, const double* pb, double* R, double* p) {
  double t[3], Rt[9];
  m3_mulv(t, Ra, pb);
  m3_mul(Rt, Ra, Rb);
  v3_add(p, t, pa);
  memcpy(R, Rt, sizeof Rt);
}

static void inertia_matrix(const sprBodyDef* b, double* A) {
  const double* I = b->inertia;
  double M[9] = {I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]};
  memcpy(A, M, sizeof M);
}

static void set_inertia(sprBodyDef* b, const double* A) {
  b->inertia[0] = A[0];
  b->inertia[1] = A[4];
  b->inertia[2] = A[8];
  b->inertia[3] = A[1];
  b->inertia[4] = A[2];
  b->inertia[5] = A[5];
}

// add body x (placed by R, p in acc's frame) to acc: masses, centres and inertias combined exactly
static void add_mass(sprBodyDef* acc, const sprBodyDef* x, const double* R, const double* p) {
  if (!(x->mass > 0)) return;
  double cx[3], Ix[9], Ia[9], T[9], Ixw[9];
  m3_mulv(cx, R, x->com);
  v3_add(cx, cx, p);
  inertia_matrix(x, Ix);
  m3_mul(T, R, Ix);
  m3_mult(Ixw, T, R);
  inertia_matrix(acc, Ia);
  double m = acc->mass + x->mass, c[3];
  for (int k = 0; k < 3; k++) c[k] = (acc->mass * acc->com[k] + x->mass * cx[k]) / m;
  double da[3], dx[3];
  v3_sub(da, acc->com, c);
  v3_sub(dx, cx, c);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      Ia[3 * a + b] += Ixw[3 * a + b] + acc->mass * ((a == b ? v3_dot(da, da) : 0) - da[a] * da[b]) +
                       x->mass * ((a == b ? v3_dot(dx, dx) : 0) - dx[a] * dx[b]);
  acc->mass = m;
  v3_copy(acc->com, c);
  set_inertia(acc, Ia);
}

// The inertia repair (balanced as MuJoCo's balanceinertia does): the principal moments are
// replaced by their mean, which satisfies the triangle inequality and is positive definite when
// the mean is positive; a 1 mm sphere's moment of the link's mass when it is not. The principal
// axes stay (they no longer matter for an isotropic inertia). Prints the change.
static void repair_inertia(Ctx* c, Link* L, sprBodyDef* b) {
  double A[9], l[3], V[9], l0[3];
  inertia_matrix(b, A);
  m3_sym_eig(A, l, V);
  memcpy(l0, l, sizeof l);
  double mean = (l[0] + l[1] + l[2]) / 3;
  if (!(mean > 0) || !isfinite(mean)) mean = 0.4 * b->mass * 1e-6;
  l[0] = l[1] = l[2] = mean;
  double B[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      B[3 * i + j] =
          V[3 * i] * l[0] * V[3 * j] + V[3 * i + 1] * l[1] * V[3 * j + 1] + V[3 * i + 2] * l[2] * V[3 * j + 2];
  set_inertia(b, B);
  spr__log(SPR_LOG_WARNING,
           "%s:%ld: link '%s': inertia repaired (rule: balance the principal moments to their "
           "mean): %.6g, %.6g, %.6g -> %.6g, %.6g, %.6g kg m^2",
           c->file, (long)xmlGetLineNo(L->node), L->name, l0[0], l0[1], l0[2], l[0], l[1], l[2]);
}

static int link_index(Ctx* c, const char* name) {
  Link* L = find_link(c, name);
  return L ? (int)(L - c->link) : -1;
}

static void resolve_tree(Ctx* c, PendingJoint* pj, int nj) {
  const int nl = c->nlink;
  int* order = malloc((size_t)nl * sizeof(int));
  int* hasmass = calloc((size_t)nl, sizeof(int));
  if (!order || !hasmass) {
    fail_at(c, c->robot, "out of memory");
    goto done;
  }
  // connect
  for (int i = 0; i < nj && !c->failed; i++) {
    pj[i].pl = link_index(c, pj[i].parent);
    pj[i].cl = link_index(c, pj[i].child);
    if (pj[i].pl < 0)
      fail_at(c, pj[i].node, "parent link '%s' does not exist", pj[i].parent);
    else if (pj[i].cl < 0)
      fail_at(c, pj[i].node, "child link '%s' does not exist", pj[i].child);
    else if (pj[i].pl == pj[i].cl)
      fail_at(c, pj[i].node, "joint '%s' joins link '%s' to itself", pj[i].name, pj[i].child);
    else if (c->link[pj[i].cl].parent_joint >= 0)
      fail_at(c, pj[i].node, "link '%s' already has parent joint '%s': a link has one parent (a URDF is a tree)",
              pj[i].child, pj[c->link[pj[i].cl].parent_joint].name);
    else
      c->link[pj[i].cl].parent_joint = i;
  }
  if (c->failed) goto done;
  int root = -1;
  for (int l = 0; l < nl && !c->failed; l++) {
    if (c->link[l].parent_joint >= 0) continue;
    if (root >= 0)
      fail_at(c, c->link[l].node,
              "links '%s' and '%s' both have no parent joint: a robot has exactly one root link "
              "(join them with a joint, or remove one)",
              c->link[root].name, c->link[l].name);
    root = l;
  }
  if (c->failed) goto done;
  if (root < 0) {
    fail_at(c, c->robot, "every link has a parent joint, so the joints form a cycle: a URDF must be a tree");
    goto done;
  }
  // breadth-first order from the root: parents before children
  int n = 0;
  order[n++] = root;
  for (int h = 0; h < n; h++)
    for (int i = 0; i < nj; i++)
      if (pj[i].pl == order[h]) order[n++] = pj[i].cl;
  if (n < nl) {
    for (int l = 0; l < nl; l++) {
      int seen = 0;
      for (int k = 0; k < n; k++) seen |= order[k] == l;
      if (!seen) {
        fail_at(c, c->link[l].node, "link '%s' is on a cycle of joints: a URDF must be a tree", c->link[l].name);
        break;
      }
    }
    goto done;
  }
  for (int l = 0; l < nl; l++) {
    Link* L = &c->link[l];
    L->body = l;
    m3_identity(L->R);
    v3_set(L->p, 0, 0, 0);
    L->acc = L->def;
  }
  for (int k = n - 1; k >= 0; k--) {
    int l = order[k];
    if (c->link[l].def.mass > 0) hasmass[l] = 1;
    if (c->link[l].parent_joint >= 0 && hasmass[l]) hasmass[pj[c->link[l].parent_joint].pl] = 1;
  }
  // a massless root with one fixed (or floating) child is dropped: the child is the root
  int first = 0;
  {
    int nchild = 0, k = -1;
    for (int i = 0; i < nj; i++)
      if (pj[i].pl == root) nchild++, k = i;
    Link* R0 = &c->link[root];
    if (R0->def.mass == 0 && nchild == 1 && pj[k].def.type == SPR_JOINT_FIXED) {
      sprRootDef* r = spr_spec_root(c->s);
      v3_copy(r->pos, pj[k].def.pos);
      v3_copy(r->rpy, pj[k].def.rpy);
      if (pj[k].floating) {
        if (!c->has_root_ext) r->type = SPR_ROOT_FLOATING;
        assume(c, A_ROOT_FLOATING, pj[k].name);
      } else {
        assume(c, A_ROOT_DROPPED, R0->name);
      }
      // the dropped link is a frame of the new root: the inverse of the joint's transform
      double Rj[9], RjT[9], pinv[3];
      m3_from_rpy(Rj, pj[k].def.rpy);
      m3_transpose(RjT, Rj);
      m3_mulv(pinv, RjT, pj[k].def.pos);
      v3_scale(pinv, pinv, -1);
      R0->body = pj[k].cl;
      memcpy(R0->R, RjT, sizeof RjT);
      v3_copy(R0->p, pinv);
      pj[k].skip = 1;
      root = pj[k].cl;
      first = 1; // order[1] is the new root
    }
  }
  for (int i = 0; i < nj && !c->failed; i++)
    if (pj[i].floating && !pj[i].skip)
      fail_at(c, pj[i].node,
              "joint '%s' is floating, which sprung allows only from a massless root link (e.g. "
              "'world') to the robot; use <sprung:root type=\"floating\"> on the root instead",
              pj[i].name);
  if (c->failed) goto done;
  // joints that move nothing with mass are frozen
  for (int i = 0; i < nj; i++)
    if (!pj[i].skip && pj[i].def.type != SPR_JOINT_FIXED && !hasmass[pj[i].cl]) {
      pj[i].frozen = 1;
      assume(c, A_FROZEN, pj[i].name);
    }
  // fuse, parents first
  for (int k = first + 1; k < n; k++) {
    int l = order[k];
    Link* L = &c->link[l];
    PendingJoint* J = &pj[L->parent_joint];
    Link* P = &c->link[J->pl];
    int B = P->body;
    double Rj[9], R[9], p[3];
    m3_from_rpy(Rj, J->def.rpy);
    compose(P->R, P->p, Rj, J->def.pos, R, p);
    int welded = J->def.type == SPR_JOINT_FIXED || J->frozen;
    char msg[256];
    if (welded && (L->def.mass == 0 || spr__check_body(&L->def, msg, sizeof msg))) {
      L->body = B;
      memcpy(L->R, R, sizeof R);
      v3_copy(L->p, p);
      add_mass(&c->link[B].acc, &L->def, R, p);
      J->skip = 1;
      assume(c, L->def.mass == 0 ? A_FUSED : A_FUSED_SINGULAR, L->name);
    } else {
      // its joint now hangs from the body P belongs to
      v3_copy(J->def.pos, p);
      rpy_of(R, J->def.rpy);
      if (L->def.mass == 0 && !J->frozen && J->def.type != SPR_JOINT_FIXED) assume(c, A_MASSLESS_MOVING, L->name);
    }
  }
  // check the bodies, add them
  for (int k = first; k < n && !c->failed; k++) {
    int l = order[k];
    Link* L = &c->link[l];
    if (L->body != l) continue;
    sprBodyDef* b = &L->acc;
    b->name = L->name;
    char msg[256];
    if (b->mass == 0) {
      memset(b->inertia, 0, sizeof b->inertia);
    } else if (spr__check_body(b, msg, sizeof msg)) {
      if (l == root && c->root_fixed) {
        b->mass = 0;
        memset(b->inertia, 0, sizeof b->inertia);
        v3_set(b->com, 0, 0, 0);
        assume(c, A_ROOT_INERTIA, L->name);
      } else if ((c->fix_inertia || !c->opt.strict) && isfinite(b->mass) && b->mass > 0) {
        repair_inertia(c, L, b);
        if (spr__check_body(b, msg, sizeof msg)) fail_at(c, L->node, "link '%s': %s (after the repair)", L->name, msg);
      } else {
        fail_at(c, L->node,
                "%s (refused under strict); correct the link's <inertial>, or let sprung repair it with "
                "<sprung:options fix_inertia=\"true\"/> (sprung sim --fix-inertia)",
                msg);
      }
    }
    if (c->failed) break;
    L->sid = spr_spec_add_body(c->s, b);
    if (L->sid == SPR_NONE) fail_at(c, L->node, "%s", spr_spec_error(c->s));
  }
  for (int l = 0; l < nl; l++) c->link[l].sid = c->link[c->link[l].body].sid;
  // joints
  for (int i = 0; i < nj && !c->failed; i++) {
    if (pj[i].skip) continue;
    PendingJoint* J = &pj[i];
    J->def.name = J->name;
    J->def.parent = c->link[J->pl].sid;
    J->def.child = c->link[J->cl].sid;
    if (J->frozen) J->def.type = SPR_JOINT_FIXED;
    if (spr_spec_add_joint(c->s, &J->def) == SPR_NONE) fail_at(c, J->node, "%s", spr_spec_error(c->s));
  }
  // meshes, in the frame of the body each link belongs to
  for (int l = 0; l < nl && !c->failed; l++) {
    Link* L = &c->link[l];
    for (int i = 0; i < L->nmesh; i++) {
      LinkMesh* lm = &L->mesh[i];
      double Rm[9], R[9], p[3], rpy[3];
      m3_from_rpy(Rm, lm->rpy);
      compose(L->R, L->p, Rm, lm->xyz, R, p);
      rpy_of(R, rpy);
      if (lm->mesh.ntri > 0 &&
          spr_spec_add_mesh(c->s, L->sid, (sprMeshKind)lm->kind, &lm->mesh, p, rpy, lm->rgba) == SPR_NONE)
        fail_at(c, L->node, "%s", spr_spec_error(c->s));
      if (lm->kind != SPR_MESH_COLLISION || c->failed) continue;
      // the same shape for contact, used on request (<sprung:contact geometry="collision"/>)
      sprGeomDef gd = spr_geom_def_default();
      gd.body = L->sid;
      gd.shape = (sprShape)lm->shape;
      v3_copy(gd.size, lm->size);
      v3_copy(gd.pos, p);
      v3_copy(gd.rpy, rpy);
      if (gd.shape == SPR_SHAPE_MESH) {
        gd.nvert = lm->mesh.nvert;
        gd.ntri = lm->mesh.ntri;
        gd.vert = lm->mesh.vert;
        gd.tri = lm->mesh.tri;
      }
      if (spr_spec_add_collision_shape(c->s, &gd) != SPR_OK) fail_at(c, L->node, "%s", spr_spec_error(c->s));
    }
  }
  // mimic couplings
  for (int i = 0; i < nj && !c->failed; i++) {
    PendingJoint* J = &pj[i];
    if (!J->mimic) continue;
    int f = spr_spec_find_joint(c->s, J->name), ld = spr_spec_find_joint(c->s, J->mimic);
    int li = -1;
    for (int k = 0; k < nj; k++)
      if (strcmp(pj[k].name, J->mimic) == 0) li = k;
    if (li < 0) {
      // a broken reference in a published file: said, and the joint moves on its own
      warn_at(c, J->node,
              "joint '%s' mimics joint '%s', which does not exist: it moves on its own (name the leader "
              "joint in <mimic joint=...>)",
              J->name, J->mimic);
      continue;
    }
    if (J->frozen || pj[li].frozen || f == SPR_NONE || ld == SPR_NONE || pj[li].def.type == SPR_JOINT_FIXED) {
      warn_at(c, J->node, "joint '%s' mimics '%s', but one of them is fixed or frozen: the coupling is dropped",
              J->name, J->mimic);
      continue;
    }
    if (spr_spec_add_coupling(c->s, f, ld, J->mimic_mult, J->mimic_offset) != SPR_OK)
      fail_at(c, J->node, "%s", spr_spec_error(c->s));
    else
      assume(c, A_MIMIC, J->name);
  }
done:
  free(order);
  free(hasmass);
}

// <sprung:options> and <sprung:root> settings the tree depends on, read before the links
static void prescan(Ctx* c, xmlNodePtr robot) {
  c->fix_inertia = c->opt.fix_inertia;
  c->density = c->opt.mesh_density > 0 ? c->opt.mesh_density : 0;
  c->root_fixed = 1;
  for (xmlNodePtr n = robot->children; n && !c->failed; n = n->next) {
    const char* en = ext_name(n);
    if (!en) continue;
    if (strcmp(en, "options") == 0) {
      char* fi = attr(n, "fix_inertia");
      if (fi) {
        if (!strcmp(fi, "true") || !strcmp(fi, "1"))
          c->fix_inertia = 1;
        else if (!strcmp(fi, "false") || !strcmp(fi, "0"))
          c->fix_inertia = c->opt.fix_inertia;
        else
          fail_at(c, n, "fix_inertia=\"%s\" must be true or false", fi);
        xmlFree(fi);
      }
      double rho = 0;
      int r = num_attr(c, n, "mesh_density", "kg/m^3", 0, &rho);
      if (r > 0 && !(rho > 0 && isfinite(rho)))
        fail_at(c, n, "mesh_density must be a positive density in kg/m^3 (got %g)", rho);
      else if (r > 0)
        c->density = rho;
    } else if (strcmp(en, "root") == 0) {
      c->has_root_ext = 1;
      char* t = attr(n, "type");
      c->root_fixed = !t || strcmp(t, "fixed") == 0;
      xmlFree(t);
    }
  }
  // the options' root replaces the file's (finish() sets it): a root that will move needs a valid
  // inertia, and a floating joint from a dropped world link no longer decides the type
  if (c->opt.root == SPR_URDF_ROOT_FLOAT_WELDED) {
    c->root_fixed = 0; // a welded root will float; a floating joint from a dropped world link still decides
  } else if (c->opt.root != SPR_URDF_ROOT_FILE) {
    c->root_fixed = c->opt.root == SPR_ROOT_FIXED;
    c->has_root_ext = 1;
  }
}

// the summary lines: what was ignored, what was assumed
static void report(Ctx* c) {
  char line[1024];
  size_t n = 0;
  line[0] = 0;
  for (int i = 0; kIgnored[i]; i++) {
    if (!c->nignored[i]) continue;
    n += (size_t)snprintf(line + n, n < sizeof line ? sizeof line - n : 0, "%s%d <%s>", n ? ", " : "", c->nignored[i],
                          kIgnored[i]);
    if (n >= sizeof line) break;
  }
  if (line[0]) spr__log(SPR_LOG_WARNING, "%s: ignored (no effect on the dynamics): %s", c->file, line);
  if (c->nmissing > 3)
    spr__log(SPR_LOG_WARNING,
             "%s: %d mesh files were not found (the first 3 are named above); the model runs without them", c->file,
             c->nmissing);
  for (int k = 0; k < A_COUNT; k++)
    if (c->assumed[k].count)
      spr__log(SPR_LOG_WARNING, "%s: assumed: %s: %s", c->file, kAssumeText[k], c->assumed[k].names);
}

// ---------------------------------------------------------------- document

// A revolute joint's initial value above this (rad) with limits set is almost surely a unit slip.
#define TWO_PI 6.283185307179586

// What the options change once the file is read (the root joint, where contact comes from), and
// the warnings a run would otherwise meet in silence, once per model: initial joint values
// outside their limits (the limit spring throws them), a revolute value over 2 pi with limits,
// a floating model that touches nothing.
static void finish(Ctx* c) {
  sprSpec* s = c->s;
  sprRootDef r = *spr_spec_root(s);
  int root = c->opt.root;
  if (root == SPR_URDF_ROOT_FLOAT_WELDED) {
    root = r.type == SPR_ROOT_FIXED ? SPR_ROOT_FLOATING : SPR_URDF_ROOT_FILE;
    if (root == SPR_ROOT_FLOATING)
      spr__log(SPR_LOG_WARNING,
               "%s: assumed: the file welds the robot to the world; it floats here (--root fixed "
               "keeps it welded)",
               c->file);
  }
  if (root != SPR_URDF_ROOT_FILE) {
    if (root < SPR_ROOT_FIXED || root > SPR_ROOT_FLOATING) {
      fail_at(c, c->robot,
              "root type %d is unknown (the sprRootType values, SPR_URDF_ROOT_FILE or "
              "SPR_URDF_ROOT_FLOAT_WELDED)",
              root);
      return;
    }
    if ((int)r.type != root) {
      const sprRootDef d = spr_root_def_default();
      r.type = (sprRootType)root;
      memcpy(r.q0, d.q0, sizeof r.q0);
      memset(r.qd0, 0, sizeof r.qd0);
      if (r.type == SPR_ROOT_SLIDER && v3_norm(r.axis) < 1e-12) v3_copy(r.axis, d.axis);
      if (spr_spec_set_root(s, &r) != SPR_OK) {
        fail_at(c, c->robot, "root: %s", spr_spec_error(s));
        return;
      }
    }
  }
  const int floating = r.type != SPR_ROOT_FIXED;
  int mode = c->opt.contact;
  if (mode < SPR_URDF_CONTACT_AUTO || mode > SPR_URDF_CONTACT_NONE) {
    fail_at(c, c->robot, "contact mode %d is unknown (auto, collision, points, none)", mode);
    return;
  }
  const int declared = spr_spec_contact_count(s) + spr_spec_geom_count(s);
  if (mode == SPR_URDF_CONTACT_AUTO)
    mode = floating && declared == 0 ? SPR_URDF_CONTACT_COLLISION : SPR_URDF_CONTACT_POINTS;
  if (mode == SPR_URDF_CONTACT_COLLISION) {
    // every link's <collision> shapes, except links whose laws the file already gave, with
    // spr_urdf_collision_params()
    const sprContactParams p = spr_urdf_collision_params();
    int made = 0;
    for (int b = 0; b < spr_spec_body_count(s); b++) {
      int has = 0;
      for (int g = 0; g < spr_spec_geom_count(s) && !has; g++) has = spr_spec_geom(s, g)->body == b;
      int n = has ? 0 : spr_spec_use_collision(s, b, &p);
      if (n > 0) made += n;
    }
    if (made > 0 && c->opt.contact == SPR_URDF_CONTACT_AUTO)
      spr__log(SPR_LOG_WARNING,
               "%s: assumed: the model floats and declares no contact: its links' %d <collision> shapes touch "
               "the ground (contact=collision; contact=none turns this off)",
               c->file, made);
    if (made == 0 && spr_spec_geom_count(s) == 0 && c->opt.contact == SPR_URDF_CONTACT_COLLISION) {
      fail_at(c, c->robot, "contact=collision: the model has no <collision> shapes");
      return;
    }
    if (made == 0 && declared == 0 && floating)
      spr__log(SPR_LOG_WARNING,
               "%s: the model floats but has no contact: no <sprung:contact> and no <collision> "
               "shape, so it falls through the ground",
               c->file);
  } else if (mode == SPR_URDF_CONTACT_NONE) {
    spr__log(SPR_LOG_WARNING, "%s: contact=none: the model touches nothing%s", c->file,
             c->contact_skipped ? " (its <sprung:contact> elements are ignored)" : "");
  } else if (floating && declared == 0) {
    spr__log(SPR_LOG_WARNING,
             "%s: the model floats but declares no contact (contact=points): it falls through the "
             "ground",
             c->file);
  }
  // initial values against the limits
  char out[512] = "", wrap[512] = "";
  int nout = 0, nwrap = 0;
  for (int j = 0; j < spr_spec_joint_count(s); j++) {
    const sprJointDef* J = spr_spec_joint(s, j);
    if (!J->limited || J->type == SPR_JOINT_FIXED) continue;
    if (J->q0 < J->lower || J->q0 > J->upper) {
      size_t n = strlen(out);
      if (n + 80 < sizeof out)
        snprintf(out + n, sizeof out - n, "%s'%s' %g outside [%g, %g]", nout ? ", " : "", J->name, J->q0, J->lower,
                 J->upper);
      nout++;
    }
    if (J->type == SPR_JOINT_REVOLUTE && fabs(J->q0) > TWO_PI) {
      size_t n = strlen(wrap);
      if (n + 40 < sizeof wrap) snprintf(wrap + n, sizeof wrap - n, "%s'%s' %g rad", nwrap ? ", " : "", J->name, J->q0);
      nwrap++;
    }
  }
  if (nout)
    spr__log(SPR_LOG_WARNING,
             "%s: %d joint(s) start outside their limits, where the limit spring throws them: %s%s "
             "(set q0 inside the range: <sprung:joint q0=...>, or --set JOINT.q=...)",
             c->file, nout, out, (int)strlen(out) + 80 >= (int)sizeof out ? ", ..." : "");
  if (nwrap)
    spr__log(SPR_LOG_WARNING, "%s: %d revolute joint(s) with limits start beyond 2 pi: %s (degrees given as radians?)",
             c->file, nwrap, wrap);
}

static sprSpec* build(Ctx* c, xmlDocPtr doc) {
  xmlNodePtr root = xmlDocGetRootElement(doc);
  if (!root || !is_elem(root, "robot")) {
    fail_at(c, root, "the document element must be <robot>");
    return NULL;
  }
  c->robot = root;
  c->s = spr_spec_new();
  if (!c->s) {
    spr__err(c->err, c->errsz, "out of memory");
    return NULL;
  }
  if (c->is_file && spr_spec_add_file(c->s, c->file) != SPR_OK) {
    spr__err(c->err, c->errsz, "out of memory");
    return NULL;
  }
  char* rname = attr(root, "name");
  if (rname) spr_spec_set_name(c->s, rname);
  xmlFree(rname);
  prescan(c, root);

  // pass 1: links
  for (xmlNodePtr n = root->children; n && !c->failed; n = n->next)
    if (is_elem(n, "link")) read_link(c, n);
  if (!c->failed && c->nlink == 0) fail_at(c, root, "the robot has no <link>");

  // pass 2: joints, then the tree (frames fused, roots resolved, bodies and joints added)
  int nj = 0;
  for (xmlNodePtr n = root->children; n; n = n->next)
    if (is_elem(n, "joint")) nj++;
  PendingJoint* pj = calloc((size_t)nj + 1, sizeof *pj);
  if (!pj) {
    spr_spec_free(c->s);
    c->s = NULL;
    spr__err(c->err, c->errsz, "out of memory");
    return NULL;
  }
  int k = 0;
  for (xmlNodePtr n = root->children; n && !c->failed; n = n->next)
    if (is_elem(n, "joint")) read_joint(c, n, &pj[k++]);
  if (!c->failed) resolve_tree(c, pj, k);
  for (int i = 0; i < nj; i++) {
    xmlFree(pj[i].name);
    xmlFree(pj[i].parent);
    xmlFree(pj[i].child);
    xmlFree(pj[i].mimic);
  }
  free(pj);

  // pass 3: extensions (plugins first), then warn about unknown top-level elements
  for (int pass = 0; pass < 2 && !c->failed; pass++) {
    for (xmlNodePtr n = root->children; n && !c->failed; n = n->next) {
      if (n->type != XML_ELEMENT_NODE) continue;
      const char* en = ext_name(n);
      if (!en) {
        if (pass == 1 && !is_elem(n, "link") && !is_elem(n, "joint")) {
          if (in_list(kIgnoredTop, (const char*)n->name))
            count_ignored(c, (const char*)n->name);
          else
            warn_at(c, n, "unknown element <%s> ignored", (const char*)n->name);
        }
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
  if (!c->failed) finish(c);
  if (c->failed) {
    spr_spec_free(c->s);
    c->s = NULL;
  } else {
    report(c);
  }
  return c->s;
}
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

// pybullet writes <?xml version="0.0"?>, which libxml2 refuses, and generated files often put
// white space before the declaration, which XML forbids. Such a declaration is blanked out
// (spaces, so line numbers stay), and the text read as XML 1.0 in UTF-8. Returns the rewritten
// copy (to free), or NULL if the text needs none.
static char* fix_xml_decl(const char* buf, size_t len) {
  size_t bom = 0, i;
  if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB && (unsigned char)buf[2] == 0xBF)
    bom = 3;
  for (i = bom; i < len && (buf[i] == ' ' || buf[i] == '\t' || buf[i] == '\r' || buf[i] == '\n'); i++) {}
  if (len - i < 6 || strncmp(buf + i, "<?xml", 5) != 0) return NULL;
  size_t end = i;
  while (end + 1 < len && !(buf[end] == '?' && buf[end + 1] == '>')) end++;
  if (end + 1 >= len) return NULL; // unterminated: libxml2 reports it
  int bad_version = 0;
  for (size_t k = i; k + 7 < end; k++)
    if (strncmp(buf + k, "version", 7) == 0) {
      const char* v = buf + k + 7;
      while (v < buf + end && (*v == ' ' || *v == '=')) v++;
      if (v < buf + end && (*v == '"' || *v == '\'')) bad_version = !(v[1] == '1' && v[2] == '.');
      break;
    }
  if (i == bom && !bad_version) return NULL;
  char* out = malloc(len + 1);
  if (!out) return NULL;
  memcpy(out, buf, len);
  out[len] = 0;
  for (size_t k = i; k < end + 2; k++)
    if (out[k] != '\n') out[k] = ' ';
  return out;
}

static void free_links(Ctx* c) {
  for (int l = 0; l < c->nlink; l++) {
    xmlFree(c->link[l].name);
    for (int i = 0; i < c->link[l].nmesh; i++) spr_mesh_free(&c->link[l].mesh[i].mesh);
    free(c->link[l].mesh);
  }
  free(c->link);
  c->link = NULL;
  c->nlink = 0;
}

// URDF has no use for entity declarations, and expanding them is how a small file becomes
// gigabytes (one 100 KB entity used 2,000 times): the first declaration stops the parse
static void refuse_entity(void* ctx, const xmlChar* name, int type, const xmlChar* pub, const xmlChar* sys,
                          xmlChar* content) {
  (void)type;
  (void)pub;
  (void)sys;
  (void)content;
  xmlParserCtxtPtr ctxt = ctx;
  FirstError* f = ctxt->_private;
  if (f && !f->have) {
    f->have = 1;
    f->line = ctxt->input ? ctxt->input->line : 0;
    snprintf(f->msg, sizeof f->msg, "entity declarations are not supported (<!ENTITY %s>)", (const char*)name);
  }
  xmlStopParser(ctxt);
}

// libxml2 sets up its global state on first use; two threads doing that at once race
static pthread_once_t xml_once = PTHREAD_ONCE_INIT;
static void xml_init(void) { xmlInitParser(); }

static sprSpec* parse(const char* buf, size_t len, const char* file, int is_file, const char* dir,
                      const sprUrdfOptions* opt, char* err, size_t errsz) {
  pthread_once(&xml_once, xml_init);
  if (len > (size_t)INT_MAX) {
    spr__err(err, errsz, "%s: %zu bytes is more than a URDF may hold (%d)", file, len, INT_MAX);
    return NULL;
  }
  Ctx c;
  memset(&c, 0, sizeof c);
  c.file = file;
  c.is_file = is_file;
  c.err = err;
  c.errsz = errsz;
  c.opt = opt ? *opt : spr_urdf_options_default();
  snprintf(c.dir, sizeof c.dir, "%s", dir);
  char* fixed = fix_xml_decl(buf, len);
  if (fixed) {
    buf = fixed;
    assume(&c, A_XML_VERSION, file);
  }
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (!ctxt) {
    free(fixed);
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  FirstError fe;
  memset(&fe, 0, sizeof fe);
  ctxt->_private = &fe;
  if (ctxt->sax) ctxt->sax->entityDecl = refuse_entity;
  xmlSetStructuredErrorFunc(&fe, first_error); // libxml2 keeps this per thread
  xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, file, NULL,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOBLANKS);
  xmlSetStructuredErrorFunc(NULL, NULL);
  free(fixed);
  if (!doc || fe.have) {
    if (!fe.have) {
      const xmlError* e = xmlCtxtGetLastError(ctxt);
      fe.line = e ? e->line : 0;
      snprintf(fe.msg, sizeof fe.msg, "%s", e && e->message ? e->message : "not well-formed XML");
    }
    size_t n = strlen(fe.msg);
    while (n > 0 && (fe.msg[n - 1] == '\n' || fe.msg[n - 1] == ' ')) fe.msg[--n] = 0;
    spr__err(err, errsz, "%s:%d: malformed XML: %s", file, fe.line, fe.msg);
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    return NULL;
  }
  sprSpec* s = build(&c, doc);
  free_links(&c);
  xmlFreeDoc(doc);
  xmlFreeParserCtxt(ctxt);
  return s;
}

sprContactParams spr_urdf_collision_params(void) {
  sprContactParams p = spr_contact_params_default();
  // damping that grows with the depth (Hunt-Crossley, n = 1): no force jump at touchdown, and a
  // light link's contact is not dominated by a damper tuned for the whole robot
  p.normal = SPR_NORMAL_HUNT_CROSSLEY;
  p.n = 1;
  p.c = 3 * p.k; // N s/m^2: chosen so that the Go2 and Bolt drops settle (tests/cli_own_robot_test.sh)
  p.friction = SPR_FRICTION_STICK_SLIP;
  p.d_t = 2; // N s/m: a light stiction damper, for the same reason
  return p;
}

sprUrdfOptions spr_urdf_options_default(void) {
  sprUrdfOptions o;
  memset(&o, 0, sizeof o);
  o.root = SPR_URDF_ROOT_FILE;
  o.contact = SPR_URDF_CONTACT_AUTO;
  return o;
}

static const char* const kContactNames[] = {"auto", "collision", "points", "none"};

const char* spr_urdf_contact_name(int contact) {
  return contact >= 0 && contact < (int)(sizeof kContactNames / sizeof kContactNames[0]) ? kContactNames[contact]
                                                                                         : NULL;
}

sprStatus spr_urdf_contact_from_name(const char* name, int* out) {
  for (int i = 0; name && i < (int)(sizeof kContactNames / sizeof kContactNames[0]); i++)
    if (strcmp(name, kContactNames[i]) == 0) {
      if (out) *out = i;
      return SPR_OK;
    }
  return SPR_ERR_INVALID;
}

sprSpec* spr_urdf_parse_opt(const char* xml, size_t len, const char* source, const sprUrdfOptions* opt, char* err,
                            size_t errsz) {
  if (!xml) {
    spr__err(err, errsz, "no URDF text");
    return NULL;
  }
  return parse(xml, len, source ? source : "<string>", 0, ".", opt, err, errsz);
}

sprSpec* spr_urdf_parse(const char* xml, size_t len, const char* source, char* err, size_t errsz) {
  return spr_urdf_parse_opt(xml, len, source, NULL, err, errsz);
}

sprSpec* spr_urdf_load_opt(const char* path, const sprUrdfOptions* opt, char* err, size_t errsz) {
  if (!path) {
    spr__err(err, errsz, "no URDF path");
    return NULL;
  }
  if (strlen(path) >= sizeof((Ctx*)0)->dir) {
    spr__err(err, errsz, "cannot read '%.200s...': the path is longer than %zu bytes", path, sizeof((Ctx*)0)->dir - 1);
    return NULL;
  }
  FILE* f = fopen(path, "rb");
  if (!f) {
    spr__err(err, errsz, "cannot open '%s': %s", path, strerror(errno));
    return NULL;
  }
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || S_ISDIR(st.st_mode) || !S_ISREG(st.st_mode)) {
    int dir = fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode);
    fclose(f);
    spr__err(err, errsz, "cannot read '%s': %s", path, dir ? "it is a directory" : "not a regular file");
    return NULL;
  }
  if (st.st_size > INT_MAX) {
    fclose(f);
    spr__err(err, errsz, "'%s' is %lld bytes: more than a URDF may hold (%d)", path, (long long)st.st_size, INT_MAX);
    return NULL;
  }
  size_t n = (size_t)st.st_size;
  char* buf = malloc(n + 1);
  if (!buf || fread(buf, 1, n, f) != n) {
    fclose(f);
    free(buf);
    spr__err(err, errsz, "cannot read '%s'%s", path, buf ? "" : ": out of memory");
    return NULL;
  }
  fclose(f);
  buf[n] = 0;
  char dir[sizeof((Ctx*)0)->dir];
  snprintf(dir, sizeof dir, "%s", path);
  char* slash = strrchr(dir, '/');
  if (slash)
    *slash = 0;
  else
    snprintf(dir, sizeof dir, ".");
  sprSpec* s = parse(buf, (size_t)n, path, 1, dir, opt, err, errsz);
  free(buf);
  return s;
}

sprSpec* spr_urdf_load(const char* path, char* err, size_t errsz) { return spr_urdf_load_opt(path, NULL, err, errsz); }
