/* sprung — cli/view.c: pose trace -> self-contained HTML view (see view.h). The page's code is
 * cli/view_template.html, compiled in (view_template.inc, made by cmake/embed.cmake); the
 * run goes into it as one JSON block in which '<', '>' and '&' are escaped, so no text of the
 * trace (joint or body names) can end the script element or be parsed as markup. */
#include "view.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "json_out.h"
#include "sprung/csv.h"
#include "sprung/file.h"

static const char kTemplate[] = {
#include "view_template.inc"
    , 0};
#define DATA_MARK "/*SPRUNG_VIEW_DATA*/"

CliViewOptions cli_view_defaults(void) {
  CliViewOptions o = {60.0, 1000, NULL};
  return o;
}

// ------------------------------------------------------------------ the trace
typedef struct {
  char* name;
  int index, parent;
  double mass;
  char shape[16];
  double dim[3], com[3], quat[4];
} Body;

typedef struct {
  char* name;
  int body;
  double pos[3], radius;
} Contact;

typedef struct {
  char* name;
  char kind[16];
} Coord;

typedef struct {
  int body, nv, nt, gotv, gott;
  double rgba[4];
  double* v; // nv x 3, body frame, m
  int* t;    // nt x 3
} Mesh;

typedef struct {
  const char* path;
  char* model;
  int have_magic, planar;
  double ground[4];
  Body* body;
  int nbody;
  Contact* con;
  int ncon;
  Coord* coord;
  int ncoord;
  Mesh* mesh;
  int nmesh;
  sprCsv* csv; // the rows as read (include/sprung/csv.h)
  int ncol;
  long nrow;
  const double* v; // nrow x ncol, owned by csv
  // links with a ground force per link (grf_*:<link>, cop_*:<link>: "ground force per link" below)
  int nlink;
  int* link_body;    // (nlink)
  int* link_col;     // (6 nlink) cop_x, cop_y, cop_z, grf_x, grf_y, grf_z
  char** link_label; // (nlink) "z: <link>" for the ground-reaction plot
} Trace;

static void trace_free(Trace* t) {
  free(t->model);
  for (int i = 0; i < t->nbody; i++) free(t->body[i].name);
  for (int i = 0; i < t->ncon; i++) free(t->con[i].name);
  for (int i = 0; i < t->ncoord; i++) free(t->coord[i].name);
  for (int i = 0; i < t->nmesh; i++) {
    free(t->mesh[i].v);
    free(t->mesh[i].t);
  }
  free(t->mesh);
  free(t->body);
  free(t->con);
  free(t->coord);
  spr_csv_free(t->csv);
  for (int i = 0; i < t->nlink; i++) free(t->link_label[i]);
  free(t->link_body);
  free(t->link_col);
  free(t->link_label);
  memset(t, 0, sizeof *t);
}

static char* dupstr(const char* s) {
  size_t n = strlen(s) + 1;
  char* p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

// the rest of a `#` line after n fields: the name
static const char* skip_fields(const char* s, int n) {
  for (int i = 0; i < n; i++) {
    while (*s == ' ') s++;
    while (*s && *s != ' ') s++;
  }
  if (*s == ' ') s++;
  return s;
}

static int fail(const Trace* t, long line, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(const Trace* t, long line, const char* fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (line > 0)
    cli_error("%s:%ld: %s", t->path, line, msg);
  else
    cli_error("%s: %s", t->path, msg);
  return -1;
}

static int grow(void** p, int n, size_t size) {
  void* q = realloc(*p, (size_t)(n + 1) * size);
  if (!q) return -1;
  *p = q;
  return 0;
}

// every number of a '#' line goes into the page: NaN or infinity there would break it
static int all_finite(const double* v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}
#define NOT_FINITE(what) fail(t, line, "'# %s' line has a value that is not finite (the page could not draw it)", what)

static int parse_comment(Trace* t, const char* s, long line) {
  if (!strncmp(s, "# sprung trace ", 15)) {
    t->have_magic = 1;
  } else if (!strncmp(s, "# model ", 8)) {
    free(t->model);
    if (!(t->model = dupstr(s + 8))) return fail(t, line, "out of memory");
  } else if (!strncmp(s, "# ground ", 9)) {
    if (sscanf(s + 9, "%lf %lf %lf %lf", &t->ground[0], &t->ground[1], &t->ground[2], &t->ground[3]) != 4)
      return fail(t, line, "malformed '# ground' line (expected nx ny nz height)");
    if (!all_finite(t->ground, 4)) return NOT_FINITE("ground");
  } else if (!strncmp(s, "# planar ", 9)) {
    t->planar = atoi(s + 9) != 0;
  } else if (!strncmp(s, "# body ", 7)) {
    if (grow((void**)&t->body, t->nbody, sizeof(Body))) return fail(t, line, "out of memory");
    Body* b = &t->body[t->nbody];
    memset(b, 0, sizeof *b);
    if (sscanf(s + 7, "%d %d %lf %15s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &b->index, &b->parent, &b->mass,
               b->shape, &b->dim[0], &b->dim[1], &b->dim[2], &b->com[0], &b->com[1], &b->com[2], &b->quat[0],
               &b->quat[1], &b->quat[2], &b->quat[3]) != 14)
      return fail(t, line, "malformed '# body' line (expected 14 fields and a name)");
    if (!isfinite(b->mass) || !all_finite(b->dim, 3) || !all_finite(b->com, 3) || !all_finite(b->quat, 4))
      return NOT_FINITE("body");
    if (b->index != t->nbody || b->parent >= b->index || b->parent < -1)
      return fail(t, line, "'# body' line out of order (index %d, parent %d)", b->index, b->parent);
    if (!(b->name = dupstr(skip_fields(s + 7, 14)))) return fail(t, line, "out of memory");
    t->nbody++;
  } else if (!strncmp(s, "# coord ", 8)) {
    if (grow((void**)&t->coord, t->ncoord, sizeof(Coord))) return fail(t, line, "out of memory");
    Coord* c = &t->coord[t->ncoord];
    if (sscanf(s + 8, "%15s", c->kind) != 1) return fail(t, line, "malformed '# coord' line");
    if (!(c->name = dupstr(skip_fields(s + 8, 1)))) return fail(t, line, "out of memory");
    t->ncoord++;
  } else if (!strncmp(s, "# contact ", 10)) {
    if (grow((void**)&t->con, t->ncon, sizeof(Contact))) return fail(t, line, "out of memory");
    Contact* c = &t->con[t->ncon];
    if (sscanf(s + 10, "%d %lf %lf %lf %lf", &c->body, &c->pos[0], &c->pos[1], &c->pos[2], &c->radius) != 5)
      return fail(t, line, "malformed '# contact' line (expected body x y z radius and a name)");
    if (!all_finite(c->pos, 3) || !isfinite(c->radius)) return NOT_FINITE("contact");
    if (c->body < 0 || c->body >= t->nbody)
      return fail(t, line, "'# contact' names body %d, which does not exist", c->body);
    if (!(c->name = dupstr(skip_fields(s + 10, 5)))) return fail(t, line, "out of memory");
    t->ncon++;
  } else if (!strncmp(s, "# mesh ", 7)) {
    if (grow((void**)&t->mesh, t->nmesh, sizeof(Mesh))) return fail(t, line, "out of memory");
    Mesh* me = &t->mesh[t->nmesh];
    memset(me, 0, sizeof *me);
    if (sscanf(s + 7, "%d %d %d %lf %lf %lf %lf", &me->body, &me->nv, &me->nt, &me->rgba[0], &me->rgba[1], &me->rgba[2],
               &me->rgba[3]) != 7)
      return fail(t, line, "malformed '# mesh' line (expected body nvert ntri r g b a)");
    t->nmesh++;
    if (!all_finite(me->rgba, 4)) return NOT_FINITE("mesh");
    if (me->body < 0 || me->body >= t->nbody)
      return fail(t, line, "'# mesh' names body %d, which does not exist", me->body);
    if (me->nv < 3 || me->nt < 1 || me->nv > 10000000 || me->nt > 10000000)
      return fail(t, line, "'# mesh' with %d vertices and %d triangles", me->nv, me->nt);
    me->v = malloc(sizeof(double) * 3 * (size_t)me->nv);
    me->t = malloc(sizeof(int) * 3 * (size_t)me->nt);
    if (!me->v || !me->t) return fail(t, line, "out of memory");
  } else if (!strncmp(s, "# mv ", 5) || !strncmp(s, "# mt ", 5)) {
    Mesh* me = t->nmesh ? &t->mesh[t->nmesh - 1] : NULL;
    if (!me) return fail(t, line, "mesh data before any '# mesh' line");
    const int tri = s[3] == 't';
    for (const char* p = s + 5; *p;) {
      char* end;
      double x = strtod(p, &end);
      if (end == p) return fail(t, line, "malformed mesh data");
      if (tri) {
        if (me->gott == 3 * me->nt) return fail(t, line, "more triangles than the '# mesh' line says");
        if (!(x >= 0 && x < me->nv) || x != floor(x))
          return fail(t, line, "triangle corner %g is not a vertex index", x);
        me->t[me->gott++] = (int)x;
      } else {
        if (me->gotv == 3 * me->nv) return fail(t, line, "more vertices than the '# mesh' line says");
        if (!isfinite(x)) return fail(t, line, "vertex coordinate is not finite");
        me->v[me->gotv++] = x;
      }
      p = end;
      while (*p == ' ') p++;
    }
  } // other `#` lines: comments
  return 0;
}

static int read_trace(Trace* t, const char* path) {
  memset(t, 0, sizeof *t);
  t->path = path;
  t->ground[2] = 1;
  FILE* f = fopen(path, "r");
  if (!f) {
    cli_error("cannot read '%s': %s", path, strerror(errno));
    return -1;
  }
  char err[1024];
  t->csv = spr_csv_read_stream(f, path, SPR_CSV_NUMBERS | SPR_CSV_LINE_END, err, sizeof err);
  fclose(f);
  if (!t->csv) {
    cli_error("%s", err);
    return -1;
  }
  // the '#' lines describe the model; they come before the header
  const long header = spr_csv_header_line(t->csv);
  for (int i = 0; i < spr_csv_ncomments(t->csv); i++) {
    long line;
    const char* s = spr_csv_comment(t->csv, i, &line);
    if (line > header) return fail(t, line, "a '#' line after the header");
    if (parse_comment(t, s, line)) return -1;
  }
  t->ncol = spr_csv_ncols(t->csv);
  t->nrow = spr_csv_nrows(t->csv);
  t->v = spr_csv_numbers(t->csv);
  if (t->ncol < 2 || strcmp(spr_csv_column(t->csv, 0), "t") != 0)
    return fail(t, header, "not a sprung trace: the header must start with column 't' (got '%.40s')",
                spr_csv_column(t->csv, 0));
  for (long r = 0; r < t->nrow; r++) {
    const double tr = t->v[r * t->ncol];
    if (!isfinite(tr)) return fail(t, spr_csv_line(t->csv, r), "time is not finite");
    if (r > 0 && !(tr >= t->v[(r - 1) * t->ncol]))
      return fail(t, spr_csv_line(t->csv, r), "time goes backwards (%g s after %g s)", tr, t->v[(r - 1) * t->ncol]);
  }
  for (int i = 0; i < t->nmesh; i++)
    if (t->mesh[i].gotv != 3 * t->mesh[i].nv || t->mesh[i].gott != 3 * t->mesh[i].nt)
      return fail(t, 0, "mesh %d of body %d is incomplete", i, t->mesh[i].body);
  if (t->nrow == 0) return fail(t, 0, "no data rows after the header");
  const double t0 = t->v[0], t1 = t->v[(t->nrow - 1) * t->ncol];
  if (!isfinite(t1 - t0)) return fail(t, 0, "its time runs from %g s to %g s: the span is not finite", t0, t1);
  return 0;
}

// Every cell of the columns the page shows must be finite: the page's JSON cannot hold NaN or
// infinity, and a null in a pose or a plot would stop the page drawing.
static int check_finite(const Trace* t, const int* cols, int n) {
  for (long r = 0; r < t->nrow; r++)
    for (int k = 0; k < n; k++) {
      const double v = t->v[r * t->ncol + cols[k]];
      if (!isfinite(v))
        return fail(t, spr_csv_line(t->csv, r),
                    "column '%s' is %g: a view needs finite values (the page could not draw it)",
                    spr_csv_column(t->csv, cols[k]), v);
    }
  return 0;
}

static int col_index(const Trace* t, const char* prefix, const char* name) {
  size_t np = strlen(prefix);
  for (int i = 0; i < t->ncol; i++) {
    const char* c = spr_csv_column(t->csv, i);
    if (!strncmp(c, prefix, np) && !strcmp(c + np, name)) return i;
  }
  return -1;
}

// ------------------------------------------------------------------ output
// A number of the page, rounded to the digits it is drawn with (the page stays small), then
// printed by the one JSON number printer; tiny values are 0 (no -1e-17 noise in the page).
static cJSON* vnum(cJSON* parent, const char* key, double v, int digits) {
  return sj_add_num_digits(parent, key, fabs(v) < 1e-12 ? 0.0 : v, digits);
}

static void vnums(cJSON* arr, const double* v, int n, int digits) {
  for (int k = 0; k < n; k++) vnum(arr, NULL, v[k], digits);
}

// the row i and fraction a with time tt between rows i and i+1 (rows sorted by time; *hint
// is where the search starts and is advanced)
static long locate(const Trace* t, double tt, long* hint, double* a) {
  long i = *hint;
  const int nc = t->ncol;
  while (i + 1 < t->nrow && t->v[(i + 1) * nc] <= tt) i++;
  *hint = i;
  *a = 0;
  if (i + 1 < t->nrow) {
    double t0 = t->v[i * nc], t1 = t->v[(i + 1) * nc];
    *a = t1 > t0 ? fmin(fmax((tt - t0) / (t1 - t0), 0), 1) : 0;
  }
  return i;
}

static double lerp_col(const Trace* t, int c, long i, double a) {
  double v0 = t->v[i * t->ncol + c];
  return a > 0 ? (1 - a) * v0 + a * t->v[(i + 1) * t->ncol + c] : v0;
}

typedef struct {
  const char* title;
  const char* unit;
  int n;
  int col[64];
  const char* label[64];
} Plot;

static void plot_add(Plot* p, int col, const char* label) {
  if (col >= 0 && p->n < 64) {
    p->col[p->n] = col;
    p->label[p->n++] = label;
  }
}

// ------------------------------------------------------------------ ground force per link
// A trace of a model with link geoms carries per link grf_x:, grf_y:, grf_z:<link> and, with
// poses, cop_x:, cop_y:, cop_z:<link> (engine/io/trace.c): the page draws each link's ground force
// as an arrow from its centre of pressure, and the ground-reaction plot gets each link's z.
static int find_link_columns(Trace* t) {
  static const char* const ln[6] = {"cop_x:", "cop_y:", "cop_z:", "grf_x:", "grf_y:", "grf_z:"};
  const size_t nb = t->nbody > 0 ? (size_t)t->nbody : 0;
  t->link_body = calloc(nb + 1, sizeof(int));
  t->link_col = calloc(6 * nb + 6, sizeof(int));
  t->link_label = calloc(nb + 1, sizeof(char*));
  if (!t->link_body || !t->link_col || !t->link_label) return fail(t, 0, "out of memory");
  for (int b = 0; b < t->nbody; b++) {
    int* c = t->link_col + 6 * t->nlink;
    int all = 1;
    for (int k = 0; k < 6; k++) all &= (c[k] = col_index(t, ln[k], t->body[b].name)) >= 0;
    if (!all) continue;
    size_t n = strlen(t->body[b].name) + 4;
    if (!(t->link_label[t->nlink] = malloc(n))) return fail(t, 0, "out of memory");
    snprintf(t->link_label[t->nlink], n, "z: %s", t->body[b].name);
    t->link_body[t->nlink++] = b;
  }
  return 0;
}

// "links": [{"name", "body"}], "linkforce": per frame, per link: cop xyz, force xyz
static void write_links(cJSON* doc, const Trace* t, const CliViewOptions* o, long nf) {
  cJSON* links = sj_add_arr(doc, "links");
  for (int i = 0; i < t->nlink; i++) {
    cJSON* e = sj_add_obj(links, NULL);
    sj_add_str(e, "name", t->body[t->link_body[i]].name);
    sj_add_int(e, "body", t->link_body[i]);
  }
  cJSON* lf = sj_add_arr(doc, "linkforce");
  long hint = 0;
  const double t0 = t->v[0], t1 = t->v[(t->nrow - 1) * t->ncol];
  for (long k = 0; k < nf && t->nlink; k++) {
    double a, tt = fmin(t0 + (double)k / o->fps, t1);
    long i = locate(t, tt, &hint, &a);
    for (int c = 0; c < 6 * t->nlink; c++) vnum(lf, NULL, lerp_col(t, t->link_col[c], i, a), c % 6 < 3 ? 6 : 4);
  }
}

static void plot_add_links(Plot* p, const Trace* t) {
  for (int i = 0; i < t->nlink; i++) plot_add(p, t->link_col[6 * i + 5], t->link_label[i]);
}

// the plots: joint angles, joint forces, ground reaction force
static void build_plots(const Trace* t, Plot plots[3]) {
  memset(plots, 0, 3 * sizeof *plots);
  plots[0] = (Plot){"joint angles", "rad", 0, {0}, {0}};
  plots[1] = (Plot){"joint torques (actuator + prescribed + applied)", "N m", 0, {0}, {0}};
  plots[2] = (Plot){"ground reaction force", "N", 0, {0}, {0}};
  for (int c = 0; c < t->ncoord; c++) {
    if (!strcmp(t->coord[c].kind, "root")) continue;
    int angle = !strcmp(t->coord[c].kind, "revolute");
    if (angle) plot_add(&plots[0], col_index(t, "q:", t->coord[c].name), t->coord[c].name);
    plot_add(&plots[1], col_index(t, "qfrc:", t->coord[c].name), t->coord[c].name);
  }
  static const char* const gl[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) {
    char cn[8];
    snprintf(cn, sizeof cn, "grf_%s", gl[k]);
    plot_add(&plots[2], col_index(t, "", cn), gl[k]);
  }
  plot_add_links(&plots[2], t);
}

// ------------------------------------------------------------------ the page's size
// Bytes a number takes in the page at most: 6 digits, sign, point, exponent "e-100", comma.
#define NUM_BYTES 14.0

// The page without frames, over-estimated: the template, names (escaped: 6 bytes a character
// at most), meshes and plots.
static double fixed_bytes(const Trace* t, const Plot* plots, int nb) {
  double b = (double)sizeof kTemplate + 4096;
  for (int i = 0; i < t->nbody; i++) b += 6.0 * (double)strlen(t->body[i].name) + 15 * NUM_BYTES + 100;
  for (int i = 0; i < t->ncon; i++) b += 6.0 * (double)strlen(t->con[i].name) + 4 * NUM_BYTES + 100;
  for (int i = 0; i < t->nlink; i++) b += 6.0 * (double)strlen(t->body[t->link_body[i]].name) + 100;
  for (int i = 0; i < t->nmesh; i++) b += 3.0 * t->mesh[i].nv * NUM_BYTES + 3.0 * t->mesh[i].nt * 9 + 100;
  b += (double)nb * NUM_BYTES; // plot_t
  for (int p = 0; p < 3; p++)
    for (int k = 0; k < plots[p].n; k++) b += 6.0 * (double)strlen(plots[p].label[k]) + 2.0 * nb * NUM_BYTES + 100;
  return b;
}

// The frames the page holds: the span at the display rate, unless that exceeds a limit of the
// trace (CLI_VIEW_FRAMES_PER_ROW frames per row of it: more only interpolate between the same two
// rows) or of the page (CLI_VIEW_MAX_BYTES); then a lower rate, said in a note. -1 when even a
// page without frames would be too large.
static int plan_frames(const Trace* t, const CliViewOptions* o, const Plot* plots, int nb, double* fps, long* nf) {
  const double span = t->v[(t->nrow - 1) * t->ncol] - t->v[0], fps0 = o->fps; // fps may be &o->fps
  const double fixed = fixed_bytes(t, plots, nb);
  const double per_frame = NUM_BYTES * (7.0 * t->nbody + 6.0 * t->ncon + 6.0 * t->nlink);
  const double want = floor(span * fps0 + 1e-9) + 1; // a double: a span of 1e300 s does not overflow
  if (fixed + 2 * per_frame > CLI_VIEW_MAX_BYTES)
    return fail(t, 0,
                "the page would take about %.3g MB before its frames (meshes, plots), more than the %.0f MB limit",
                fixed / 1e6, CLI_VIEW_MAX_BYTES / 1e6);
  const double by_size = floor((CLI_VIEW_MAX_BYTES - fixed) / per_frame);
  const double by_rows = CLI_VIEW_FRAMES_PER_ROW * (double)t->nrow;
  const double cap = fmin(by_size, by_rows);
  *fps = fps0;
  if (want <= cap) {
    *nf = (long)want;
    return 0;
  }
  // the highest rate of three significant digits that fits: written exactly into the page
  const double r = (cap - 1) / span;
  const double scale = pow(10, floor(log10(r)) - 2);
  char text[32];
  snprintf(text, sizeof text, "%.3g", floor(r / scale) * scale);
  *fps = strtod(text, NULL);
  if (!(*fps > 0)) // a span near the largest double: no rate of one frame in it is representable
    return fail(t, 0, "spans %g s: too long for a view at any frame rate", span);
  *nf = (long)fmin(floor(span * *fps + 1e-9) + 1, cap);
  fprintf(stderr,
          "sprung: note: %s spans %.6g s in %ld rows (one per %.3g s): at %g frames/s its view would hold %.3g frames "
          "(up to %.3g MB); writing %ld frames at %g frames/s instead (at most %.0f frames per row of the trace and "
          "%.0f MB per page)\n",
          t->path, span, t->nrow, t->nrow > 1 ? span / (double)(t->nrow - 1) : span, fps0, want,
          (fixed + want * per_frame) / 1e6, *nf, *fps, CLI_VIEW_FRAMES_PER_ROW, CLI_VIEW_MAX_BYTES / 1e6);
  return 0;
}

// the first number of the page that is not finite (sj_num prints it as null), NULL if none:
// the last guard, after every input was checked
static const char* null_in(const cJSON* n, const char* key) {
  for (; n; n = n->next) {
    const char* k = n->string ? n->string : key;
    if (cJSON_IsRaw(n) && n->valuestring && !strcmp(n->valuestring, "null")) return k;
    const char* in = n->child ? null_in(n->child, k) : NULL;
    if (in) return in;
  }
  return NULL;
}

// the page's data: one JSON object, printed safe for a <script> element (SJ_HTML_SAFE)
// (o->fps is the planned rate, nf the planned frames: plan_frames)
static int write_data(FILE* f, const Trace* t, const CliViewOptions* o, const int* pc, const int* cc, const Plot* plots,
                      long nf, char* null_at, size_t null_n) {
  const double t0 = t->v[0], t1 = t->v[(t->nrow - 1) * t->ncol];
  const double dur = t1 - t0;
  cJSON* doc = cJSON_CreateObject();
  sj_add_str(doc, "format", "sprung-view-1");
  sj_add_str(doc, "model", t->model ? t->model : "");
  const char* base = strrchr(t->path, '/');
  sj_add_str(doc, "source", o->source ? o->source : base ? base + 1 : t->path);
  sj_add_int(doc, "planar", t->planar);
  sj_add_num_digits(doc, "fps", o->fps, 6); // not vnum: a lowered rate may be far below 1e-12 frames/s
  vnum(doc, "t0", t0, 9);
  vnum(doc, "t1", t1, 9);
  sj_add_int(doc, "nframe", nf);
  vnums(sj_add_arr(doc, "ground"), t->ground, 4, 9);
  cJSON* bodies = sj_add_arr(doc, "bodies");
  for (int b = 0; b < t->nbody; b++) {
    const Body* B = &t->body[b];
    cJSON* e = sj_add_obj(bodies, NULL);
    sj_add_str(e, "name", B->name);
    sj_add_int(e, "parent", B->parent);
    vnum(e, "mass", B->mass, 6);
    sj_add_str(e, "shape", B->shape);
    vnums(sj_add_arr(e, "dim"), B->dim, 3, 6);
    vnums(sj_add_arr(e, "com"), B->com, 3, 6);
    vnums(sj_add_arr(e, "quat"), B->quat, 4, 6);
  }
  cJSON* contacts = sj_add_arr(doc, "contacts");
  for (int c = 0; c < t->ncon; c++) {
    cJSON* e = sj_add_obj(contacts, NULL);
    sj_add_str(e, "name", t->con[c].name);
    sj_add_int(e, "body", t->con[c].body);
    vnums(sj_add_arr(e, "pos"), t->con[c].pos, 3, 6);
    vnum(e, "radius", t->con[c].radius, 6);
  }
  cJSON* meshes = sj_add_arr(doc, "meshes");
  for (int i = 0; i < t->nmesh; i++) {
    const Mesh* me = &t->mesh[i];
    cJSON* e = sj_add_obj(meshes, NULL);
    sj_add_int(e, "body", me->body);
    vnums(sj_add_arr(e, "rgba"), me->rgba, 4, 3);
    vnums(sj_add_arr(e, "v"), me->v, 3 * me->nv, 5);
    cJSON* tri = sj_add_arr(e, "t");
    for (int k = 0; k < 3 * me->nt; k++) sj_add_int(tri, NULL, me->t[k]);
  }
  // poses, resampled to the display rate: position interpolated, quaternion normalised lerp
  cJSON* pose = sj_add_arr(doc, "pose");
  long hint = 0;
  for (long k = 0; k < nf; k++) {
    double a, tt = fmin(t0 + (double)k / o->fps, t1);
    long i = locate(t, tt, &hint, &a);
    for (int b = 0; b < t->nbody; b++) {
      for (int c = 0; c < 3; c++) vnum(pose, NULL, lerp_col(t, pc[7 * b + c], i, a), 6);
      double q[4], dot = 0, n = 0;
      if (a > 0)
        for (int c = 0; c < 4; c++)
          dot += t->v[i * t->ncol + pc[7 * b + 3 + c]] * t->v[(i + 1) * t->ncol + pc[7 * b + 3 + c]];
      for (int c = 0; c < 4; c++) {
        double q0 = t->v[i * t->ncol + pc[7 * b + 3 + c]];
        double q1 = a > 0 ? t->v[(i + 1) * t->ncol + pc[7 * b + 3 + c]] : q0;
        q[c] = (1 - a) * q0 + a * (dot < 0 ? -q1 : q1); // q and -q are the same rotation
        n += q[c] * q[c];
      }
      n = n > 0 ? sqrt(n) : 1;
      for (int c = 0; c < 4; c++) vnum(pose, NULL, q[c] / n, 5);
    }
  }
  cJSON* contact = sj_add_arr(doc, "contact");
  hint = 0;
  for (long k = 0; k < nf && t->ncon; k++) {
    double a, tt = fmin(t0 + (double)k / o->fps, t1);
    long i = locate(t, tt, &hint, &a);
    for (int c = 0; c < 6 * t->ncon; c++) vnum(contact, NULL, lerp_col(t, cc[c], i, a), c % 6 < 3 ? 6 : 4);
  }
  write_links(doc, t, o, nf);

  // plots: min and max per time bin
  int nb = o->plot_bins;
  if (t->nrow < nb) nb = (int)t->nrow;
  cJSON* pt = sj_add_arr(doc, "plot_t");
  for (int k = 0; k < nb; k++) vnum(pt, NULL, nb > 1 ? t0 + dur * ((double)k / (nb - 1)) : t0, 7);
  cJSON* pl = sj_add_arr(doc, "plots");
  for (int p = 0; p < 3; p++) {
    if (!plots[p].n) continue;
    cJSON* po = sj_add_obj(pl, NULL);
    sj_add_str(po, "title", plots[p].title);
    sj_add_str(po, "unit", plots[p].unit);
    cJSON* series = sj_add_arr(po, "series");
    for (int s = 0; s < plots[p].n; s++) {
      int c = plots[p].col[s];
      cJSON* so = sj_add_obj(series, NULL);
      sj_add_str(so, "name", plots[p].label[s]);
      for (int side = 0; side < 2; side++) {
        cJSON* arr = sj_add_arr(so, side ? "hi" : "lo");
        long i = 0;
        for (int k = 0; k < nb; k++) {
          // bin k covers [tb - w/2, tb + w/2); each sample goes to the bin nearest to it
          double tb = nb > 1 ? t0 + dur * ((double)k / (nb - 1)) : t0, w = nb > 1 ? dur / (nb - 1) : 0;
          double lo = INFINITY, hi = -INFINITY;
          while (i < t->nrow && (k == nb - 1 || t->v[i * t->ncol] < tb + 0.5 * w)) {
            double v = t->v[i * t->ncol + c];
            if (isfinite(v)) {
              lo = fmin(lo, v);
              hi = fmax(hi, v);
            }
            i++;
          }
          if (!(lo <= hi)) { // no sample in the bin: the value between its neighbours
            long h = i > 0 ? i - 1 : 0;
            double a;
            long r = locate(t, tb, &h, &a);
            lo = hi = lerp_col(t, c, r, a);
          }
          vnum(arr, NULL, side ? hi : lo, 5);
        }
      }
    }
  }
  const char* in = doc ? null_in(doc->child, "") : NULL;
  snprintf(null_at, null_n, "%s", in ? in : ""); // copied: the key dies with the document
  int rc = in ? 0 : sj_write(f, doc, SJ_HTML_SAFE);
  cJSON_Delete(doc);
  return rc;
}

int cli_view_check_out(const char* html) {
  char err[4400];
  sprAtomicFile* out = spr_atomic_open(html, err, sizeof err); // the folder exists and is writable
  if (!out) {
    cli_error("%s", err);
    return -1;
  }
  spr_atomic_abort(out);
  return 0;
}

int cli_view_write(const char* trace, const char* html, const CliViewOptions* opt) {
  CliViewOptions o = opt ? *opt : cli_view_defaults();
  if (!(o.fps >= 1 && o.fps <= 1000)) {
    cli_error("the display rate must be within 1 to 1000 frames/s (got %g)", o.fps);
    return -1;
  }
  if (o.plot_bins < 2) o.plot_bins = 2;
  Trace t;
  if (read_trace(&t, trace)) {
    trace_free(&t);
    return -1;
  }
  int rc = 0;
  int* pc = NULL;
  int* cc = NULL;
  if (!t.have_magic || t.nbody == 0) {
    rc = fail(&t, 0,
              "has no body poses (no '# sprung trace' / '# body' lines): record it with --poses "
              "(sprung sim --poses, drop/walk --trace with --poses)");
    goto done;
  }
  pc = malloc(sizeof(int) * 7 * (size_t)t.nbody);
  cc = malloc(sizeof(int) * 6 * (size_t)(t.ncon + 1));
  if (!pc || !cc) {
    rc = fail(&t, 0, "out of memory");
    goto done;
  }
  static const char* const pn[7] = {"px:", "py:", "pz:", "qw:", "qx:", "qy:", "qz:"};
  static const char* const cn[6] = {"cp_x:", "cp_y:", "cp_z:", "cf_x:", "cf_y:", "cf_z:"};
  for (int b = 0; b < t.nbody && !rc; b++)
    for (int k = 0; k < 7 && !rc; k++)
      if ((pc[7 * b + k] = col_index(&t, pn[k], t.body[b].name)) < 0)
        rc = fail(&t, 0, "has no column '%s%s': the pose columns are missing or incomplete", pn[k], t.body[b].name);
  for (int c = 0; c < t.ncon && !rc; c++)
    for (int k = 0; k < 6 && !rc; k++)
      if ((cc[6 * c + k] = col_index(&t, cn[k], t.con[c].name)) < 0)
        rc = fail(&t, 0, "has no column '%s%s'", cn[k], t.con[c].name);
  if (!rc) rc = find_link_columns(&t);
  Plot plots[3];
  build_plots(&t, plots);
  if (!rc) rc = check_finite(&t, pc, 7 * t.nbody);
  if (!rc) rc = check_finite(&t, cc, 6 * t.ncon);
  if (!rc) rc = check_finite(&t, t.link_col, 6 * t.nlink);
  for (int p = 0; p < 3 && !rc; p++) rc = check_finite(&t, plots[p].col, plots[p].n);
  const int nb = o.plot_bins < t.nrow ? o.plot_bins : (int)t.nrow;
  long nf = 0;
  if (!rc) rc = plan_frames(&t, &o, plots, nb, &o.fps, &nf);
  if (rc) goto done;

  char err[4400];
  sprAtomicFile* out = spr_atomic_open(html, err, sizeof err);
  if (!out) {
    cli_error("%s", err);
    rc = -1;
    goto done;
  }
  FILE* f = spr_atomic_stream(out);
  const char* mark = strstr(kTemplate, DATA_MARK);
  fwrite(kTemplate, 1, (size_t)(mark - kTemplate), f);
  char null_at[64] = "";
  if (write_data(f, &t, &o, pc, cc, plots, nf, null_at, sizeof null_at) || *null_at) {
    spr_atomic_abort(out);
    if (*null_at)
      fail(&t, 0, "the view of it would hold a number that is not finite (in '%s'): '%s' not written", null_at, html);
    else
      cli_error("writing '%s' failed: out of memory", html);
    rc = -1;
    goto done;
  }
  fputs(mark + strlen(DATA_MARK), f);
  if (spr_atomic_commit(out, err, sizeof err) != SPR_OK) { // a write error too
    cli_error("%s", err);
    rc = -1;
  }
done:
  free(pc);
  free(cc);
  trace_free(&t);
  return rc;
}

// the temporary trace's slot in the library's table of temporaries (one run per process)
static int g_animate_slot = -1;

const char* cli_animate_trace(const char* user_trace, char* buf, size_t n) {
  if (user_trace) return user_trace;
  const char* dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  if ((size_t)snprintf(buf, n, "%s/sprung-animate-XXXXXX", dir) >= n) {
    cli_error("TMPDIR is too long");
    return NULL;
  }
  int fd = mkstemp(buf);
  if (fd < 0) {
    cli_error("cannot make a temporary trace in '%s': %s", dir, strerror(errno));
    return NULL;
  }
  close(fd);
  g_animate_slot = spr_temp_register(buf); // a signal during the run removes it too
  return buf;
}

void cli_animate_discard(const char* trace, const char* user_trace) {
  if (user_trace || !trace) return;
  unlink(trace);
  spr_temp_unregister(g_animate_slot);
  g_animate_slot = -1;
}

int cli_animate_finish(const char* trace, const char* user_trace, const char* html, const char* what) {
  CliViewOptions o = cli_view_defaults();
  if (!user_trace) o.source = what;
  int rc = cli_view_write(trace, html, &o);
  cli_animate_discard(trace, user_trace);
  return rc;
}
