/* sprung — cli/walk_record.c: the recorder of cli/walk_record.h. */
#include "walk_record.h"

#include "commands.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

// the recorder's columns, for cli_columns_grow / cli_columns_free
#define COLUMNS(r) \
  double** const cols[] = {&r->t,      &r->com_x,  &r->vcom_x,   &r->hip_z,    &r->q[0], \
                           &r->q[1],   &r->q[2],   &r->q_ref[0], &r->q_ref[1], &r->q_ref[2], \
                           &r->tau[0], &r->tau[1], &r->tau[2],   &r->grf,      &r->defl}; \
  const int ncol = (int)(sizeof cols / sizeof cols[0])

static int grow(WalkRecord* r) {
  COLUMNS(r);
  return cli_columns_grow(cols, ncol, r->n, &r->cap);
}

int walk_record_hook(const sprModel* m, sprData* d, void* user) {
  WalkRecord* r = user;
  if (r->failed) return 0;
  if (!r->ready) {
    for (int k = 0; k < 3; k++) {
      int j = spr_joint_id(m, spr_standard_man_joint(0, k));
      r->qa[k] = m->jnt_qadr[j];
      r->dof[k] = m->jnt_dadr[j];
    }
    r->k1 = -1;
    for (int k = 0; k < 3 && r->k1 < 0; k++) {
      char n[32];
      snprintf(n, sizeof n, "K1_%s_r", k == 0 ? "hip" : k == 1 ? "knee" : "ankle");
      int j = spr_joint_id(m, n);
      if (j >= 0 && m->jnt_nq[j] == 1) r->k1 = m->jnt_qadr[j];
    }
    r->rz = spr_coord_id(m, "wall_z");
    if (!(r->every_s > 0)) r->every_s = 0.01;
    r->every = (long)floor(r->every_s / m->opt.timestep + 0.5);
    if (r->every < 1) r->every = 1;
    r->every_rec = r->record_s > 0 ? (long)floor(r->record_s / m->opt.timestep + 0.5) : r->every;
    if (r->every_rec < 1) r->every_rec = 1;
    if (r->trace_path) {
      r->trace = spr_trace_open_opt(m, r->trace_path, r->trace_flags, r->err, sizeof r->err);
      if (!r->trace) {
        r->failed = 1;
        return 0;
      }
    }
    r->ready = 1;
  }
  const long step = r->k++;
  if (r->trace && step % r->every == 0 && spr_trace_write(r->trace, m, d) != SPR_OK) {
    snprintf(r->err, sizeof r->err, "writing %s failed", r->trace_path);
    r->failed = 1;
  }
  if (step % r->every_rec) return 0;
  if (grow(r)) {
    snprintf(r->err, sizeof r->err, "out of memory");
    r->failed = 1;
    return 0;
  }
  int i = r->n++;
  double c[3], v[3], F[3];
  spr_com(m, d, c, v);
  spr_ground_reaction(m, d, SPR_NONE, F, NULL);
  r->t[i] = d->time;
  r->com_x[i] = c[0];
  r->vcom_x[i] = v[0];
  r->hip_z[i] = d->q[r->rz];
  for (int k = 0; k < 3; k++) {
    r->q[k][i] = d->q[r->qa[k]];
    double ref[3] = {NAN, NAN, NAN};
    if (r->ref) spr_standard_man_reference(r->ref, 0, k, d->time, ref);
    r->q_ref[k][i] = ref[0];
    // motion input: the prescribed force; torque input: the applied one (the other is zero)
    r->tau[k][i] = d->qfrc_prescribed[r->dof[k]] + d->qfrc_applied[r->dof[k]];
  }
  r->grf[i] = F[2];
  r->defl[i] = r->k1 >= 0 ? d->q[r->k1] : NAN;
  return 0;
}

void walk_record_free(WalkRecord* r) {
  COLUMNS(r);
  cli_columns_free(cols, ncol);
  spr_trace_abort(r->trace); // still open: the run did not finish
  r->trace = NULL;
  r->n = r->cap = 0;
}

void walk_moving_average(const double* y, int n, int w, double* out) {
  if (w < 1) w = 1;
  for (int i = 0; i < n; i++) {
    int a = i - w / 2, b = a + w;
    if (a < 0 || b > n) {
      out[i] = NAN;
      continue;
    }
    double s = 0;
    for (int k = a; k < b; k++) s += y[k];
    out[i] = s / w;
  }
}

static int has_gait(const char* dir) {
  char p[2 * PATH_MAX + 64];
  struct stat st;
  snprintf(p, sizeof p, "%s/gait/fourier_coefficients_joint_angles.csv", dir);
  return stat(p, &st) == 0;
}

const char* cli_data_dir(const char* option, const char* argv0) {
  static char buf[PATH_MAX + 32];
  (void)argv0;
  if (option) return option;
  const char* e = getenv("SPRUNG_DATA_DIR");
  if (e && *e) return e;
  char exe[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = 0;
    char* slash = strrchr(exe, '/');
    if (slash) {
      *slash = 0;
      static const char* const rel[] = {"../share/sprung/data", "../../data"};
      for (int i = 0; i < 2; i++) {
        snprintf(buf, sizeof buf, "%s/%s", exe, rel[i]);
        if (has_gait(buf)) return buf;
      }
    }
  }
  return spr_data_dir();
}
