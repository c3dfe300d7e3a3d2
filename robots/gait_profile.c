/* sprung — robots/gait_profile.c: joint-angle profiles over one gait cycle (standard_man.h),
 * read at run time from data/gait/: the 8-harmonic Fourier fits, or the sampled tables through
 * a periodic cubic spline (C2, so the prescribed accelerations are continuous). */
#define _GNU_SOURCE 1 /* dladdr */
#include <dlfcn.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/csv.h"
#include "sprung/robots/standard_man.h"

#define DEG (M_PI / 180.0)
#define NHARM 8

struct sprGaitProfile {
  sprGait gait;
  int fourier;
  double c[3][1 + 2 * NHARM]; // a0, a1, b1, ..., a8, b8 (rad)
  double fit_err[3];          // deg
  int n;                      // table samples
  double* y[3];               // rad (n)
  double* m2[3];              // spline second derivatives in phi (n)
  double period, speed;
  char source[1200];
};

#ifndef SPRUNG_DATA_DIR
#define SPRUNG_DATA_DIR "data"
#endif
#ifndef SPRUNG_DATA_RELDIR
#define SPRUNG_DATA_RELDIR "share/sprung/data"
#endif

// An installed library finds its data beside itself (<prefix>/lib/.. /share/sprung/data), so a
// package moved to another prefix still works; the build tree falls back to the source's data/.
static int has_gait_dir(const char* dir) {
  char p[PATH_MAX + 8];
  struct stat st;
  snprintf(p, sizeof p, "%.*s/gait", PATH_MAX - 8, dir);
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static pthread_once_t g_data_once = PTHREAD_ONCE_INIT;
static char g_data_dir[PATH_MAX];
static const char g_marker = 0; // an object inside this library, for dladdr

static void find_data_dir(void) {
  Dl_info info;
  snprintf(g_data_dir, sizeof g_data_dir, "%s", SPRUNG_DATA_DIR);
  if (!dladdr(&g_marker, &info) || !info.dli_fname) return;
  const char* slash = strrchr(info.dli_fname, '/');
  if (!slash) return;
  char cand[PATH_MAX];
  int n = snprintf(cand, sizeof cand, "%.*s/../%s", (int)(slash - info.dli_fname), info.dli_fname, SPRUNG_DATA_RELDIR);
  if (n > 0 && n < (int)sizeof cand - 8 && has_gait_dir(cand)) memcpy(g_data_dir, cand, (size_t)n + 1);
}

const char* spr_data_dir(void) {
  const char* e = getenv("SPRUNG_DATA_DIR");
  if (e && *e) return e;
  pthread_once(&g_data_once, find_data_dir);
  return g_data_dir;
}

sprStatus spr_gait_from_name(const char* name, sprGait* out) {
  if (!name || !out) return SPR_ERR_INVALID;
  if (!strcmp(name, "walk"))
    *out = SPR_GAIT_WALK;
  else if (!strcmp(name, "run"))
    *out = SPR_GAIT_RUN;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_gait_source_from_name(const char* name, sprGaitSource* out) {
  if (!name || !out) return SPR_ERR_INVALID;
  if (!strcmp(name, "fourier"))
    *out = SPR_GAIT_FOURIER;
  else if (!strcmp(name, "table"))
    *out = SPR_GAIT_TABLE;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

const char* spr_gait_name(sprGait g) { return g == SPR_GAIT_RUN ? "run" : "walk"; }

// ---------------------------------------------------------------- the data set of each gait

typedef struct {
  const char* fourier_key; // 'gait' column of the Fourier file
  const char* table_file;
  const char* table_col[3];
  const char* st_gait; // spatiotemporal file: gait and dataset rows giving the stride time
  const char* st_dataset;
  const char* st_speed_dataset; // the row giving the profile's own speed
} GaitData;

static const GaitData kGait[2] = {
    {"walk_winter",
     "winter_walking_normal_cadence_joint_angles_grf.csv",
     {"hip_flex_r_deg", "knee_flex_r_deg", "ankle_dorsi_r_deg"},
     "walk",
     "Winter normal cadence",
     "Winter normal cadence"},
    // the Fukuchi files hold no stride time: subject P01 (1.73 m, 73 kg, 3.47 m/s) gives it
    {"run_fukuchi3p5",
     "fukuchi2017_running_3p5ms_joint_angles.csv",
     {"mean_hip_flex_deg", "mean_knee_flex_deg", "mean_ankle_dorsi_deg"},
     "run",
     "BioMAC IMU2D normrunning",
     "Fukuchi 2017 treadmill 3.5 m/s"},
};
static const char* const kJointKey[3] = {"hip_flex_deg", "knee_flex_deg", "ankle_dorsi_deg"};
static const char* const kGenericCol[3] = {"hip_deg", "knee_deg", "ankle_deg"};

static void join(char* out, size_t n, const char* dir, const char* file) {
  snprintf(out, n, "%s/gait/%s", dir && *dir ? dir : spr_data_dir(), file);
}

// stride time and speed of a gait from spatiotemporal_walking_running.csv
static int spatiotemporal(const char* dir, sprGait gait, double* period, double* speed, char* err, size_t errsz) {
  char path[1024];
  join(path, sizeof path, dir, "spatiotemporal_walking_running.csv");
  sprCsv* c = spr_csv_read(path, 0, err, errsz);
  if (!c) return -1;
  int cg = spr_csv_find(c, "gait"), cd = spr_csv_find(c, "dataset"), ct = spr_csv_find(c, "stride_time_s"),
      cs = spr_csv_find(c, "speed_m_s");
  if (cg < 0 || cd < 0 || ct < 0 || cs < 0) {
    snprintf(err, errsz, "%s:%d: the header lacks gait, dataset, speed_m_s or stride_time_s", path,
             (int)spr_csv_header_line(c));
    spr_csv_free(c);
    return -1;
  }
  const GaitData* g = &kGait[gait];
  int found_t = 0, found_v = 0, bad = 0;
  for (int r = 0; r < (int)spr_csv_nrows(c) && !bad; r++) {
    if (strcmp(spr_csv_text(c, r, cg), g->st_gait)) continue;
    const char* ds = spr_csv_text(c, r, cd);
    if (!found_t && !strcmp(ds, g->st_dataset)) {
      bad = spr_csv_number(c, r, ct, period, err, errsz);
      found_t = !bad;
    }
    if (!bad && !found_v && !strcmp(ds, g->st_speed_dataset)) {
      bad = spr_csv_number(c, r, cs, speed, err, errsz);
      found_v = !bad;
    }
  }
  int ok = found_t && found_v;
  if (!ok && !bad)
    snprintf(err, errsz, "%s: no '%s' row for dataset '%s'", path, g->st_gait,
             found_t ? g->st_speed_dataset : g->st_dataset);
  spr_csv_free(c);
  return ok ? 0 : -1;
}

static sprGaitProfile* profile_new(sprGait gait) {
  sprGaitProfile* g = calloc(1, sizeof *g);
  if (g) {
    g->gait = gait;
    for (int j = 0; j < 3; j++) g->fit_err[j] = NAN;
  }
  return g;
}

void spr_gait_profile_free(sprGaitProfile* g) {
  if (!g) return;
  for (int j = 0; j < 3; j++) {
    free(g->y[j]);
    free(g->m2[j]);
  }
  free(g);
}

// ---------------------------------------------------------------- Fourier fits

static int load_fourier(const char* dir, sprGaitProfile* g, char* err, size_t errsz) {
  char path[1024];
  join(path, sizeof path, dir, "fourier_coefficients_joint_angles.csv");
  sprCsv* c = spr_csv_read(path, 0, err, errsz);
  if (!c) return -1;
  int rc = -1;
  int cg = spr_csv_find(c, "gait"), cj = spr_csv_find(c, "joint"), ce = spr_csv_find(c, "max_err_deg");
  int cc[1 + 2 * NHARM];
  char name[8];
  cc[0] = spr_csv_find(c, "a0");
  for (int k = 1; k <= NHARM; k++) {
    snprintf(name, sizeof name, "a%d", k);
    cc[2 * k - 1] = spr_csv_find(c, name);
    snprintf(name, sizeof name, "b%d", k);
    cc[2 * k] = spr_csv_find(c, name);
  }
  for (int i = 0; i < 1 + 2 * NHARM; i++)
    if (cc[i] < 0) cg = -1;
  if (cg < 0 || cj < 0 || ce < 0) {
    snprintf(err, errsz, "%s:%d: the header lacks gait, joint, a0..a%d, b1..b%d or max_err_deg", path,
             (int)spr_csv_header_line(c), NHARM, NHARM);
    goto done;
  }
  const char* key = kGait[g->gait].fourier_key;
  for (int j = 0; j < 3; j++) {
    int row = -1;
    for (int r = 0; r < (int)spr_csv_nrows(c) && row < 0; r++)
      if (!strcmp(spr_csv_text(c, r, cg), key) && !strcmp(spr_csv_text(c, r, cj), kJointKey[j])) row = r;
    if (row < 0) {
      snprintf(err, errsz, "%s: no row for gait '%s', joint '%s'", path, key, kJointKey[j]);
      goto done;
    }
    for (int i = 0; i < 1 + 2 * NHARM; i++) {
      double v;
      if (spr_csv_number(c, row, cc[i], &v, err, errsz)) goto done;
      g->c[j][i] = v * DEG;
    }
    if (spr_csv_number(c, row, ce, &g->fit_err[j], err, errsz)) goto done;
  }
  snprintf(g->source, sizeof g->source, "%s (%s, %d harmonics)", path, key, NHARM);
  g->fourier = 1;
  rc = 0;
done:
  spr_csv_free(c);
  return rc;
}

// ---------------------------------------------------------------- tables

// periodic cubic spline: M[i-1] + 4 M[i] + M[i+1] = 6 n^2 (y[i+1] - 2 y[i] + y[i-1]) (phi step
// 1/n), solved by Gauss-Seidel (strictly diagonally dominant: the error halves every sweep)
static void spline(const double* y, double* M, int n) {
  const double s = 6.0 * n * (double)n;
  double scale = 0;
  for (int i = 0; i < n; i++) {
    M[i] = 0;
    double r = s * (y[(i + 1) % n] - 2 * y[i] + y[(i + n - 1) % n]);
    if (fabs(r) > scale) scale = fabs(r);
  }
  for (int it = 0; it < 400; it++) {
    double change = 0;
    for (int i = 0; i < n; i++) {
      double r = s * (y[(i + 1) % n] - 2 * y[i] + y[(i + n - 1) % n]);
      double v = (r - M[(i + n - 1) % n] - M[(i + 1) % n]) / 4.0;
      if (fabs(v - M[i]) > change) change = fabs(v - M[i]);
      M[i] = v;
    }
    if (change <= 1e-15 * (scale + 1e-300)) break;
  }
}

static int find_col(const sprCsv* c, sprGait gait, int j) {
  int k = spr_csv_find(c, kGait[gait].table_col[j]);
  return k >= 0 ? k : spr_csv_find(c, kGenericCol[j]);
}

static int load_table_file(const char* path, sprGaitProfile* g, char* err, size_t errsz) {
  sprCsv* c = spr_csv_read(path, 0, err, errsz);
  if (!c) return -1;
  int rc = -1;
  int cp = spr_csv_find(c, "pct_gc"), cj[3];
  for (int j = 0; j < 3; j++) cj[j] = find_col(c, g->gait, j);
  if (cp < 0 || cj[0] < 0 || cj[1] < 0 || cj[2] < 0) {
    snprintf(err, errsz,
             "%s:%d: the header needs pct_gc and the hip, knee and ankle columns (%s, %s, %s or %s, %s, %s)", path,
             (int)spr_csv_header_line(c), kGait[g->gait].table_col[0], kGait[g->gait].table_col[1],
             kGait[g->gait].table_col[2], kGenericCol[0], kGenericCol[1], kGenericCol[2]);
    goto done;
  }
  if ((int)spr_csv_nrows(c) < 8) {
    snprintf(err, errsz, "%s: %d rows; a gait cycle needs at least 8 samples", path, (int)spr_csv_nrows(c));
    goto done;
  }
  double* pct = malloc((size_t)(int)spr_csv_nrows(c) * sizeof(double));
  double* val = malloc((size_t)(int)spr_csv_nrows(c) * 3 * sizeof(double));
  if (!pct || !val) {
    free(pct);
    free(val);
    snprintf(err, errsz, "out of memory");
    goto done;
  }
  int bad = 0;
  for (int r = 0; r < (int)spr_csv_nrows(c) && !bad; r++) {
    bad = spr_csv_number(c, r, cp, &pct[r], err, errsz);
    for (int j = 0; j < 3 && !bad; j++) bad = spr_csv_number(c, r, cj[j], &val[3 * r + j], err, errsz);
  }
  const double step = bad ? 0 : pct[1] - pct[0];
  if (!bad && fabs(pct[0]) > 1e-9) {
    snprintf(err, errsz, "%s:%d: the table must start at pct_gc = 0 (foot strike), not %g", path,
             (int)spr_csv_line(c, 0), pct[0]);
    bad = 1;
  }
  if (!bad && !(step > 0 && step <= 100.0 / 8)) {
    snprintf(err, errsz, "%s:%d: pct_gc must rise in equal steps of at most 12.5 %% (it goes from %g to %g)", path,
             (int)spr_csv_line(c, 1), pct[0], pct[1]);
    bad = 1;
  }
  for (int r = 1; r < (int)spr_csv_nrows(c) && !bad; r++)
    if (fabs(pct[r] - pct[r - 1] - step) > 1e-6 * step) {
      snprintf(err, errsz, "%s:%d: gap in the table: pct_gc goes from %g to %g, but the table's step is %g", path,
               (int)spr_csv_line(c, r), pct[r - 1], pct[r], step);
      bad = 1;
    }
  int n = (int)spr_csv_nrows(c);
  const double last = pct[(int)spr_csv_nrows(c) - 1];
  if (!bad && fabs(last - 100.0) <= 1e-6 * step) {
    // a closing 100 % row must repeat the 0 % row
    for (int j = 0; j < 3 && !bad; j++)
      if (fabs(val[3 * (n - 1) + j] - val[j]) > 0.05) {
        snprintf(err, errsz, "%s:%d: non-periodic end: at 100 %% column '%s' is %g deg, at 0 %% it is %g deg", path,
                 (int)spr_csv_line(c, n - 1), spr_csv_column(c, cj[j]), val[3 * (n - 1) + j], val[j]);
        bad = 1;
      }
    n--;
  } else if (!bad && fabs(last + step - 100.0) > 1e-6 * step) {
    snprintf(err, errsz, "%s:%d: the table ends at %g %%; one gait cycle needs rows up to %g %% (or 100 %%)", path,
             (int)spr_csv_line(c, (int)spr_csv_nrows(c) - 1), last, 100.0 - step);
    bad = 1;
  }
  // the end must join the start smoothly: the second differences across the wrap within three
  // times the largest one inside the table, away from its first and last samples (Winter's
  // knee at heel strike: 1.6 times)
  for (int j = 0; j < 3 && !bad; j++) {
    double inner = 0;
    for (int i = 2; i < n - 2; i++)
      inner = fmax(inner, fabs(val[3 * (i + 1) + j] - 2 * val[3 * i + j] + val[3 * (i - 1) + j]));
    double w0 = fabs(val[3 * 1 + j] - 2 * val[j] + val[3 * (n - 1) + j]);
    double w1 = fabs(val[j] - 2 * val[3 * (n - 1) + j] + val[3 * (n - 2) + j]);
    double w = fmax(w0, w1);
    if (w > 3 * inner + 0.5) {
      snprintf(err, errsz,
               "%s:%d: non-periodic end: column '%s' jumps from %g deg (%g %%) to %g deg (0 %%), a kink of %.3g deg "
               "against at most %.3g deg inside the table",
               path, (int)spr_csv_line(c, n - 1), spr_csv_column(c, cj[j]), val[3 * (n - 1) + j], pct[n - 1], val[j], w,
               inner);
      bad = 1;
    }
  }
  if (!bad) {
    g->n = n;
    for (int j = 0; j < 3 && !bad; j++) {
      g->y[j] = malloc((size_t)n * sizeof(double));
      g->m2[j] = malloc((size_t)n * sizeof(double));
      if (!g->y[j] || !g->m2[j]) {
        snprintf(err, errsz, "out of memory");
        bad = 1;
        break;
      }
      for (int i = 0; i < n; i++) g->y[j][i] = val[3 * i + j] * DEG;
      spline(g->y[j], g->m2[j], n);
    }
  }
  free(pct);
  free(val);
  if (!bad) {
    snprintf(g->source, sizeof g->source, "%s (%d samples, periodic cubic spline)", path, n);
    rc = 0;
  }
done:
  spr_csv_free(c);
  return rc;
}

sprGaitProfile* spr_gait_profile_load(const char* data_dir, sprGait gait, sprGaitSource source, char* err,
                                      size_t errsz) {
  if (gait != SPR_GAIT_WALK && gait != SPR_GAIT_RUN) {
    snprintf(err, errsz, "unknown gait %d (walk, run)", (int)gait);
    return NULL;
  }
  if (source != SPR_GAIT_FOURIER && source != SPR_GAIT_TABLE) {
    snprintf(err, errsz, "unknown profile source %d (fourier, table)", (int)source);
    return NULL;
  }
  sprGaitProfile* g = profile_new(gait);
  if (!g) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  int bad;
  if (source == SPR_GAIT_FOURIER) {
    bad = load_fourier(data_dir, g, err, errsz);
  } else {
    char path[1024];
    join(path, sizeof path, data_dir, kGait[gait].table_file);
    bad = load_table_file(path, g, err, errsz);
  }
  if (!bad) bad = spatiotemporal(data_dir, gait, &g->period, &g->speed, err, errsz);
  if (!bad && !(g->period > 0)) {
    snprintf(err, errsz, "stride time of the %s data must be positive (got %g s)", spr_gait_name(gait), g->period);
    bad = 1;
  }
  if (bad) {
    spr_gait_profile_free(g);
    return NULL;
  }
  return g;
}

sprGaitProfile* spr_gait_profile_load_table(const char* path, sprGait gait, double period, double speed, char* err,
                                            size_t errsz) {
  if (!path) {
    snprintf(err, errsz, "no table file given");
    return NULL;
  }
  if (gait != SPR_GAIT_WALK && gait != SPR_GAIT_RUN) {
    snprintf(err, errsz, "unknown gait %d (walk, run)", (int)gait);
    return NULL;
  }
  if (!(period > 0) || !isfinite(period)) {
    snprintf(err, errsz, "the stride time must be positive (got %g s)", period);
    return NULL;
  }
  sprGaitProfile* g = profile_new(gait);
  if (!g) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  if (load_table_file(path, g, err, errsz)) {
    spr_gait_profile_free(g);
    return NULL;
  }
  g->period = period;
  g->speed = speed;
  return g;
}

double spr_gait_profile_period(const sprGaitProfile* g) { return g ? g->period : NAN; }
double spr_gait_profile_speed(const sprGaitProfile* g) { return g ? g->speed : NAN; }

sprStatus spr_gait_profile_set_period(sprGaitProfile* g, double period) {
  if (!g || !(period > 0) || !isfinite(period)) return SPR_ERR_INVALID;
  g->period = period;
  return SPR_OK;
}

int spr_gait_profile_nsamples(const sprGaitProfile* g) { return g && !g->fourier ? g->n : 0; }

double spr_gait_profile_fit_error(const sprGaitProfile* g, int joint) {
  return g && g->fourier && joint >= 0 && joint < 3 ? g->fit_err[joint] : NAN;
}

const char* spr_gait_profile_source(const sprGaitProfile* g) { return g ? g->source : ""; }

void spr_gait_profile_eval(const sprGaitProfile* g, int joint, double phi, double* q, double* dq, double* ddq) {
  double a = 0, b = 0, c = 0;
  if (g && joint >= 0 && joint < 3) {
    phi -= floor(phi);
    if (g->fourier) {
      const double* k = g->c[joint];
      a = k[0];
      // harmonic h's cos and sin by the angle-addition recurrence from the fundamental's: one
      // sin/cos pair per call instead of NHARM (this runs in every evaluation of a motion-input
      // walk, for every joint); the recurrence's round-off over 8 harmonics is a few ulp
      const double c1 = cos(2 * M_PI * phi), s1 = sin(2 * M_PI * phi);
      double cs = 1, sn = 0;
      for (int h = 1; h <= NHARM; h++) {
        const double cn = cs * c1 - sn * s1;
        sn = sn * c1 + cs * s1;
        cs = cn;
        double w = 2 * M_PI * h;
        double ak = k[2 * h - 1], bk = k[2 * h];
        a += ak * cs + bk * sn;
        b += w * (-ak * sn + bk * cs);
        c += -w * w * (ak * cs + bk * sn);
      }
    } else {
      const int n = g->n;
      const double h = 1.0 / n;
      double x = phi * n;
      int i = (int)floor(x);
      if (i >= n) i = n - 1;
      if (i < 0) i = 0;
      double t = x - i, u = 1 - t;
      int i1 = (i + 1) % n;
      const double *y = g->y[joint], *M = g->m2[joint];
      a = u * y[i] + t * y[i1] + h * h / 6.0 * ((u * u * u - u) * M[i] + (t * t * t - t) * M[i1]);
      b = (y[i1] - y[i]) / h + h / 6.0 * (-(3 * u * u - 1) * M[i] + (3 * t * t - 1) * M[i1]);
      c = u * M[i] + t * M[i1];
    }
  }
  if (q) *q = a;
  if (dq) *dq = b;
  if (ddq) *ddq = c;
}
