/* labels: unit;hostile */
/* sprung tests — hostile/test_hostile_terrain.c: issue 29's terrain side. Terrain files and
 * height-field CSVs with lines of any length, bare \r line ends, NUL bytes and oversized values;
 * sizes, spacings, heights and sample counts beyond the limits (collision_priv.h, rule in
 * docs/guide/contact-and-terrain.md); a NaN or far-away state over a height field (an ODE
 * assertion before); ODE out of memory under an address-space limit (a C++ exception before);
 * `none` alone: no ground at all. Each case asserts the status and the message's file, line and
 * parameter. cli_hostile_terrain.sh covers the command line. */
#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fixtures.h"
#include "replay.h"
#include "collision_priv.h"
#include "sprung/csv.h"

static char g_dir[256];

static const char* tmp_path(const char* name) {
  static char p[4][512];
  static int k = 0;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/%s", g_dir, name);
  return p[k];
}

static const char* write_file(const char* name, const char* text, size_t n) {
  const char* p = tmp_path(name);
  FILE* f = fopen(p, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, n, f), n);
  fclose(f);
  return p;
}
#define WRITE(name, lit) write_file(name, lit, sizeof(lit) - 1)

static int setup(void** state) {
  (void)state;
  snprintf(g_dir, sizeof g_dir, "/tmp/sprung_hostile_terrain_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void** state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

// load the terrain file into a fresh spec: the status; the spec's message in msg
static sprStatus load(const char* path, char* msg, int* nterr, int* no_plane) {
  sprSpec* s = spr_spec_new();
  sprStatus st = spr_spec_load_terrain(s, path);
  snprintf(msg, SPR_ERROR_SIZE, "%s", spr_spec_error(s));
  if (nterr) *nterr = spr_spec_terrain_count(s);
  if (no_plane) *no_plane = s->cgeom ? s->cgeom->no_ground_plane : 0;
  spr_spec_free(s);
  return st;
}

static void expect_refused(const char* path, const char* a, const char* b) {
  char msg[SPR_ERROR_SIZE];
  sprStatus st = load(path, msg, NULL, NULL);
  if (st == SPR_OK) fail_msg("%s loaded; expected an error with '%s'", path, a);
  assert_contains(msg, a);
  if (b) assert_contains(msg, b);
}

// a line longer than the old 4095-byte buffer is read whole: the comment's tail is no directive
static void test_long_lines(void** state) {
  (void)state;
  size_t n = 5000;
  char* t = malloc(n + 64);
  memset(t, 'x', n);
  memcpy(t, "# ", 2);
  strcpy(t + n - 20, " box size=1,1,1\nsphere radius=0.1\n"); // (before: "box size=1,1,1" became an element)
  char msg[SPR_ERROR_SIZE];
  int nt = -1;
  assert_int_equal(load(write_file("long_comment.terrain", t, strlen(t)), msg, &nt, NULL), SPR_OK);
  assert_int_equal(nt, 1);
  free(t);
  // a line over 1 MiB is refused with its line number, not split
  n = SPR__TERRAIN_LINE_MAX + 10;
  t = malloc(n + 64);
  strcpy(t, "sphere radius=0.1\n");
  memset(t + 18, ' ', n);
  strcpy(t + n, "box size=1,1,1\n");
  expect_refused(write_file("huge_line.terrain", t, strlen(t)), "huge_line.terrain:2: line longer than 1048575 bytes",
                 NULL);
  free(t);
}

// values: beyond the old 511-byte cut they are read whole; over SPR__TERRAIN_VALUE_MAX refused
static void test_long_values(void** state) {
  (void)state;
  // z = 000...01 (600 zeros) = 1; cut at 511 bytes it read 0
  char v[700] = "0,0,";
  memset(v + 4, '0', 600);
  strcpy(v + 604, "1");
  sprGeomDef g = spr_geom_def_default();
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_terrain_def_set(&g, "xyz", v, err, sizeof err), SPR_OK);
  assert_true(g.pos[2] == 1.0);
  char line[800];
  snprintf(line, sizeof line, "box size=1,1,1 xyz=%s\n", v);
  char msg[SPR_ERROR_SIZE];
  assert_int_equal(load(write_file("long_value.terrain", line, strlen(line)), msg, NULL, NULL), SPR_OK);
  // 4096 bytes: refused, naming the line and the parameter
  char* t = malloc(5000);
  strcpy(t, "# a\nbox size=");
  memset(t + 13, '1', 4096);
  strcpy(t + 13 + 4096, "\n");
  expect_refused(write_file("huge_value.terrain", t, strlen(t)), "huge_value.terrain:2: parameter 'size'",
                 "value of 4096 bytes, longer than the 4095 allowed");
  free(t);
  // a relative file name longer than the old 2048-byte buffer is not cut: 21 directories of 99
  // characters, the height field at the end
  char rel[2200] = "", dir[2600];
  for (int i = 0; i < 21; i++) {
    size_t k = strlen(rel);
    memset(rel + k, 'a' + i, 99);
    rel[k + 99] = '/';
    rel[k + 100] = 0;
    snprintf(dir, sizeof dir, "%s/%s", g_dir, rel);
    assert_int_equal(mkdir(dir, 0700), 0);
  }
  strcat(rel, "grid.csv");
  snprintf(dir, sizeof dir, "%s/%s", g_dir, rel);
  FILE* f = fopen(dir, "w");
  assert_non_null(f);
  fputs("0,0\n0,0.02\n", f);
  fclose(f);
  t = malloc(3000);
  snprintf(t, 3000, "heightfield dx=0.1 dy=0.1 file=%s\n", rel);
  int nt = 0;
  assert_int_equal(load(write_file("long_name.terrain", t, strlen(t)), msg, &nt, NULL), SPR_OK);
  assert_int_equal(nt, 1);
  free(t);
}

// \r, \r\n and \n all end a line, in terrain files and in the CSV reader
static void test_line_ends(void** state) {
  (void)state;
  char msg[SPR_ERROR_SIZE];
  int nt = -1, none = -1;
  // before: \r was a blank, so "sphere" became a key of the box line ("must be KEY=VALUE")
  const char* p = WRITE("cr.terrain", "box size=1,1,1\rsphere radius=0.1\r\n# c\rnone\n");
  assert_int_equal(load(p, msg, &nt, &none), SPR_OK);
  assert_int_equal(nt, 2);
  assert_int_equal(none, 1);
  // a mistake after a bare \r is reported on its own line
  expect_refused(WRITE("cr_bad.terrain", "box size=1,1,1\rbox size=1,1\r"), "cr_bad.terrain:2:", "size");
  char err[SPR_ERROR_SIZE];
  sprCsv* c = spr_csv_read(WRITE("cr.csv", "a,b\r1,2\r3,4\r\n5,6\n7,8"), SPR_CSV_NUMBERS, err, sizeof err);
  if (!c) fail_msg("%s", err);
  assert_int_equal(spr_csv_nrows(c), 4);
  assert_int_equal(spr_csv_ncols(c), 2);
  assert_true(spr_csv_numbers(c)[3] == 4.0 && spr_csv_numbers(c)[6] == 7.0);
  assert_int_equal(spr_csv_line(c, 3), 5);
  spr_csv_free(c);
  // a height field with \r rows: 3 rows of 2
  p = WRITE("cr_hf.csv", "0,0\r0,0.01\r0,0\r");
  WRITE("cr_hf.terrain", "heightfield file=cr_hf.csv dx=0.1 dy=0.1\n");
  sprSpec* s = spr_spec_new();
  assert_int_equal(spr_spec_load_terrain(s, tmp_path("cr_hf.terrain")), SPR_OK);
  assert_int_equal(s->cgeom->terr[0].hf_nx, 2);
  assert_int_equal(s->cgeom->terr[0].hf_ny, 3);
  assert_true(s->cgeom->terr[0].hf_height[3] == 0.01);
  spr_spec_free(s);
  (void)p;
}

// NUL bytes: refused with the line, and the CSV reader stops at the first one
static void test_nul(void** state) {
  (void)state;
  expect_refused(write_file("nul.terrain", "none\nbox\0size=1\n", 16), "nul.terrain:2: contains a NUL byte", NULL);
  char err[SPR_ERROR_SIZE];
  assert_null(spr_csv_read(write_file("nul.csv", "a,b\n1,\0002\n", 9), 0, err, sizeof err));
  assert_contains(err, "nul.csv:2: contains a NUL byte");
  // a height field that is not a regular file (/dev/zero never ends)
  WRITE("dev.terrain", "heightfield file=/dev/zero dx=0.1 dy=0.1\n");
  expect_refused(tmp_path("dev.terrain"), "dev.terrain:1:", "'/dev/zero': not a regular file");
  // 'none' takes no keys
  expect_refused(WRITE("none_key.terrain", "none height=1\n"), "none_key.terrain:1: 'none'", "takes no keys");
}

// every size, position and height beyond the limits, each naming the line and the parameter
static void test_limits(void** state) {
  (void)state;
  static const struct {
    const char *text, *a, *b;
  } C[] = {
      {"box size=1e300,1,1\n", "lim.terrain:1: terrain 0 (box): parameter size: 1e+300 m",
       "beyond the limit of 10000 m"},
      {"box size=1e-300,1,1\n", "parameter size: 1e-300 m", "below the limit of 1e-06 m"},
      {"box size=1,1,1 xyz=0,1e300,0\n", "parameter xyz: 1e+300 m", "from the origin"},
      {"sphere radius=1e300\n", "parameter radius: 1e+300 m", "beyond"},
      {"capsule radius=0.1 length=2e4\n", "parameter length: 20000 m", "beyond"},
      {"cylinder radius=1e-7 length=1\n", "parameter radius: 1e-07 m", "below"},
      {"plane height=1e300\n", "parameter height: 1e+300 m", "beyond"},
      {"# two\n\nheightfield file=g.csv dx=1e-300 dy=0.1\n",
       "lim.terrain:3:", "parameter dx: 1e-300 m is below the limit of 0.0001 m"},
      {"heightfield file=g.csv dx=0.1 dy=1e300\n", "parameter dy: 1e+300 m", "beyond the limit of 10000 m"},
      {"heightfield file=g.csv dx=6000 dy=0.1\n", "parameter dx x (columns - 1): 12000 m", "beyond"},
      {"heightfield file=high.csv dx=0.1 dy=0.1\n", "high.csv:2: column 3: height 1e+300 m", "beyond the limit"},
      {"heightfield file=hole.csv dx=0.1 dy=0.1\n", "hole.csv:1: column 2: height is nan", "a hole"},
  };
  WRITE("g.csv", "0,0,0\n0,0,0.5\n");
  WRITE("high.csv", "0,0,0\n0,0,1e300\n");
  WRITE("hole.csv", "0,nan,0\n0,0,0\n");
  for (size_t i = 0; i < sizeof C / sizeof C[0]; i++) {
    const char* p = write_file("lim.terrain", C[i].text, strlen(C[i].text));
    expect_refused(p, C[i].a, C[i].b);
  }
  // the same limits through the API (an array height field)
  sprSpec* s = spr_spec_new();
  double h[4] = {0, 0, 0, 2e4};
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_HEIGHTFIELD;
  t.hf_nx = t.hf_ny = 2;
  t.hf_height = h;
  t.hf_dx = t.hf_dy = 0.1;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "height at row 1, column 1 is 20000: beyond the limit");
  h[3] = 0;
  t.hf_dx = 1e-5;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "parameter dx: 1e-05 m is below the limit of 0.0001 m");
  t.hf_dx = 0.1;
  assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE); // within them: accepted
  spr_spec_free(s);
}

// sample counts: over the machine's limit refused before the grid is parsed; the API the same
// without reading the array
static void test_cell_limit(void** state) {
  (void)state;
  double gb = 0;
  const long limit = spr__hf_cell_limit(&gb);
  assert_true(limit > 0 && limit <= SPR__HF_CELLS_MAX);
  assert_true(gb > 0);
  enum { W = 8192 };
  char* row = malloc(2 * W + 1);
  for (int i = 0; i < W; i++) row[2 * i] = '0', row[2 * i + 1] = ',';
  row[2 * W - 1] = '\n';
  const long rows = limit / W + 1; // the count passes the limit on this line
  FILE* f = fopen(tmp_path("huge.csv"), "wb");
  assert_non_null(f);
  fputs("# a comment, with commas, that holds no cells,,,,\n", f);
  for (long r = 0; r < rows; r++) fwrite(row, 1, 2 * W, f);
  fclose(f);
  free(row);
  WRITE("huge.terrain", "heightfield file=huge.csv dx=0.01 dy=0.01\n");
  char a[128];
  snprintf(a, sizeof a, "huge.csv:%ld: the height field has more than %ld cells", rows + 1, limit);
  expect_refused(tmp_path("huge.terrain"), "huge.terrain:1:", a);
  unlink(tmp_path("huge.csv"));
  // an array of 5000 x 5000 > 2^24: refused before any height is read (h holds 4)
  sprSpec* s = spr_spec_new();
  double h[4] = {0};
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_HEIGHTFIELD;
  t.hf_nx = t.hf_ny = 5000;
  t.hf_height = h;
  t.hf_dx = t.hf_dy = 1e-3;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "5000 x 5000 heights: more than the limit of");
  spr_spec_free(s);
}

// a floating ball (radius r, 1 kg) at height z0, optionally over a height field of n x n
// samples spaced dx; a point contact at its centre when r == 0
static sprSpec* ball(double r, double z0, int n, double dx, double* h) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("ball", 1, 0, 0, 0, 1e-2);
  int id = spr_spec_add_body(s, &b);
  sprRootDef rd = spr_root_def_default();
  rd.type = SPR_ROOT_FLOATING;
  rd.pos[2] = z0;
  spr_spec_set_root(s, &rd);
  if (r > 0) {
    sprGeomDef g = spr_geom_def_default();
    g.body = id;
    g.size[0] = r;
    assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  } else {
    sprContactDef c = spr_contact_def_default();
    c.body = id;
    assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  }
  if (n) {
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_HEIGHTFIELD;
    t.hf_nx = t.hf_ny = n;
    t.hf_height = h;
    t.hf_dx = t.hf_dy = dx;
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    spr_spec_set_ground_plane(s, 0);
  }
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  return s;
}

// a geom covering more samples than ODE's collider handles per step is refused at compile time,
// naming the terrain, its spacing and the geom
static void test_zone_limit(void** state) {
  (void)state;
  double* h = calloc(100 * 100, sizeof(double));
  sprSpec* s = ball(0.5, 1, 100, 1e-3, h); // 1 m across on 1 mm: 100 x 100 samples (the whole grid)
  char err[SPR_ERROR_SIZE];
  assert_null(spr_compile(s, err, sizeof err));
  assert_contains(err,
                  "terrain 'terrain0': parameters dx=0.001 dy=0.001 m: geom 'ball:g0' (1 m across) covers up to "
                  "10000 of its samples");
  assert_contains(err, "more than the 4096");
  spr_spec_free(s);
  s = ball(0.02, 1, 100, 1e-3, h); // 4 cm across: 43 x 43 samples
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  spr_model_free(m);
  spr_spec_free(s);
  free(h);
}

// a NaN or far-away state over a height field stops the step, named (before: ODE's assertion
// "(nMinX < nMaxX) && (nMinZ < nMaxZ)" aborted the process)
static void test_state_over_hfield(void** state) {
  (void)state;
  double h[16] = {0};
  sprSpec* s = ball(0.05, 0.06, 4, 0.1, h);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_OK);
  d->q[2] = NAN;
  assert_int_not_equal(spr_step(m, d), SPR_OK);
  assert_contains(d->error, "geom 'ball:g0' of body 'ball'");
  assert_contains(d->error, "not a finite pose: the state diverged");
  spr_data_reset(m, d);
  d->q[0] = 2e6;
  assert_int_not_equal(spr_step(m, d), SPR_OK);
  assert_contains(d->error, "beyond 1e6 m from the origin");
  spr_data_free(d);
  spr_model_free(m);
}

// a geom whose AABB starts at a height field's far edge to within rounding (sane, finite
// values): ODE's cell range is empty and it asserted "(nMinX < nMaxX) && (nMinZ < nMaxZ)",
// aborting the process; now the pair is left out (it overlaps no cell)
static void test_hfield_edge(void** state) {
  (void)state;
  double h[16] = {0};
  int n = 0;
  for (int trial = 0; trial < 300; trial++) { // (trial 138 aborted: a box's far side at the +y edge)
    const double dx = 0.1 * (1 + (trial % 97) * 0.013), R = 0.05 * (1 + (trial % 13) * 0.1), W = 3 * dx;
    const int side = trial % 4;
    const double e = (trial / 4 % 7 - 3) * 1e-17; // a few ulps either way
    sprSpec* s = spr_spec_new();
    sprBodyDef b = fx_body("b", 1, 0, 0, 0, 1e-2);
    int id = spr_spec_add_body(s, &b);
    sprRootDef r = spr_root_def_default();
    r.type = SPR_ROOT_FLOATING;
    r.pos[0] = side == 0 ? W / 2 + R + e : side == 1 ? -W / 2 - R + e : 0;
    r.pos[1] = side == 2 ? W / 2 + R + e : side == 3 ? -W / 2 - R + e : 0;
    spr_spec_set_root(s, &r);
    sprGeomDef g = spr_geom_def_default();
    g.body = id;
    g.shape = trial % 2 ? SPR_SHAPE_SPHERE : SPR_SHAPE_BOX;
    g.size[0] = g.size[1] = g.size[2] = R;
    assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_HEIGHTFIELD;
    t.hf_nx = t.hf_ny = 4;
    t.hf_height = h;
    t.hf_dx = t.hf_dy = dx;
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    spr_spec_set_ground_plane(s, 0);
    fx_set_dt(s, 1e-4, SPR_INTEGRATOR_EULER);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    assert_int_equal(spr_step(m, d), SPR_OK);
    n++;
    spr_data_free(d);
    spr_model_free(m);
  }
  assert_int_equal(n, 300);
}

// `none` alone: no ground at all. A point contact falls freely through where the floor was:
// z(t) = z0 - g t^2 / 2 (closed form; RK4 is exact on a quadratic), no contact force
static void test_none_alone(void** state) {
  (void)state;
  sprSpec* s = ball(0, 0.01, 0, 0, NULL);
  assert_int_equal(spr_spec_load_terrain(s, WRITE("none.terrain", "# nothing under the robot\nnone\n")), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  assert_int_equal(spr_model_has_geometry(m), 1);
  assert_int_equal(spr_model_terrain_count(m), 0);
  sprData* d = fx_data(m);
  double fmax = 0;
  for (int k = 0; k < 2000; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    fmax = fmax > d->con_fn[0] ? fmax : d->con_fn[0];
  }
  const double t = d->time;
  assert_near(t, 0.2, 1e-12);
  assert_near(d->body_xpos[2], 0.01 - 0.5 * 9.81 * t * t, 1e-12);
  assert_true(fmax == 0.0);
  spr_data_free(d);
  spr_model_free(m);
}

#if defined(__SANITIZE_ADDRESS__)
#define SPR_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPR_ASAN 1
#endif
#endif

// ODE out of memory: under an address-space limit the height-field warm-up's new[] throws
// std::bad_alloc (a 64 x 64 grid fully under a geom reserves ~250 MB of plane lists); the shim
// turns it into an error. Before, the exception went through C and the process aborted. In a
// child process (the limit is process-wide); skipped under ASan, which needs its address space.
static void test_ode_out_of_memory(void** state) {
  (void)state;
#ifdef SPR_ASAN
  skip();
#else
  double h[64 * 64];
  for (int k = 0; k < 64 * 64; k++) h[k] = 1e-3 * ((k * 7919) % 13);
  sprSpec* s = ball(0.35, 0.5, 64, 0.01, h); // 70 cm across on 1 cm: the whole grid
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  spr_spec_free(s);
  fflush(NULL);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    // this process's mapped size now, plus 64 MB
    long pages = 0;
    FILE* f = fopen("/proc/self/statm", "r");
    if (!f || fscanf(f, "%ld", &pages) != 1) _exit(3);
    fclose(f);
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (64u << 20);
    if (setrlimit(RLIMIT_AS, &rl)) _exit(4);
    sprData* d = spr_data_new(m, err, sizeof err);
    if (d) _exit(5); // it fitted: the test proves nothing
    _exit(strstr(err, "out of memory") ? 0 : 6);
  }
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  if (WIFSIGNALED(status)) fail_msg("the child died of signal %d (an exception escaped?)", WTERMSIG(status));
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  // without the limit the same model makes its data
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) fail_msg("%s", err);
  assert_int_equal(spr_step(m, d), SPR_OK);
  spr_data_free(d);
  spr_model_free(m);
#endif
}

int spr_fuzz_terrain_one(const uint8_t* data, size_t size); // tests/fuzz/fuzz_terrain.c

// the terrain fuzzer's regression inputs (tests/hostile/corpus/*.terrain: inputs that crashed,
// aborted or hung it) and its seeds, through its own code: none may crash, leak or trip a
// sanitizer (this suite runs under ASan/UBSan in scripts/test)
static void test_replay_corpus(void** state) {
  (void)state;
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus", ".terrain", spr_fuzz_terrain_one);
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/tests/fuzz/terrain_seeds", ".terrain", spr_fuzz_terrain_one) +
              replay_dir(SPRUNG_SOURCE_DIR "/examples/terrain", ".terrain", spr_fuzz_terrain_one);
  print_message("replayed %d regression inputs and %d seeds\n", n, seeds);
  assert_true(n >= 6);
  assert_true(seeds >= 8);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_long_lines),
      cmocka_unit_test(test_long_values),
      cmocka_unit_test(test_line_ends),
      cmocka_unit_test(test_nul),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_cell_limit),
      cmocka_unit_test(test_zone_limit),
      cmocka_unit_test(test_state_over_hfield),
      cmocka_unit_test(test_hfield_edge),
      cmocka_unit_test(test_none_alone),
      cmocka_unit_test(test_ode_out_of_memory),
      cmocka_unit_test(test_replay_corpus),
  };
  spr_set_log_level(SPR_LOG_ERROR);
  return cmocka_run_group_tests(tests, setup, teardown);
}
