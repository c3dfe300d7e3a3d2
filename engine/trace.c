/* sprung — engine/trace.c: the CSV recorder. Columns are fixed when the trace is opened;
 * each row is written from the data's current (always consistent) evaluation. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

struct sprTrace {
  FILE* f;
  int ncol;
  char** names;
  int io_error;
};

static int add_col(sprTrace* t, int* cap, const char* fmt, const char* a, const char* b) {
  if (t->ncol == *cap) {
    int nc = *cap ? 2 * *cap : 64;
    char** nn = realloc(t->names, (size_t)nc * sizeof(char*));
    if (!nn) return -1;
    t->names = nn;
    *cap = nc;
  }
  char buf[256];
  snprintf(buf, sizeof buf, fmt, a ? a : "", b ? b : "");
  t->names[t->ncol] = spr__strdup(buf);
  if (!t->names[t->ncol]) return -1;
  t->ncol++;
  return 0;
}

static const char* const kActCols[] = {"tau", "tau_gearbox", "tau_motor", "tau_elastic", "E_elastic", "P_motor", "P_diss"};
static const char* const kTopCols[] = {"com_x", "com_y", "com_z", "vcom_x", "vcom_y", "vcom_z", "E_kin", "E_grav",
                                       "E_elastic", "E_total", "W_in", "W_diss", "E_residual"};

sprTrace* spr_trace_open(const sprModel* m, const char* path, char* err, size_t errsz) {
  if (!m || !path) {
    spr__err(err, errsz, "model or path is NULL");
    return NULL;
  }
  sprTrace* t = calloc(1, sizeof *t);
  if (!t) {
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  int cap = 0, bad = 0;
  bad |= add_col(t, &cap, "t", NULL, NULL);
  for (int k = 0; k < m->nq; k++) bad |= add_col(t, &cap, "q:%s", m->q_name[k], NULL);
  for (int k = 0; k < m->nv; k++) bad |= add_col(t, &cap, "qd:%s", m->dof_name[k], NULL);
  for (size_t k = 0; k < sizeof kTopCols / sizeof kTopCols[0]; k++) bad |= add_col(t, &cap, "%s", kTopCols[k], NULL);
  for (int a = 0; a < m->nact; a++) {
    for (size_t k = 0; k < sizeof kActCols / sizeof kActCols[0]; k++)
      bad |= add_col(t, &cap, "%s:%s", kActCols[k], m->act_name[a]);
    for (int k = 0; k < m->act_plugin[a]->nextra; k++)
      bad |= add_col(t, &cap, "%s:%s", m->act_plugin[a]->extra_names[k], m->act_name[a]);
  }
  for (int c = 0; c < m->ncontact; c++) {
    bad |= add_col(t, &cap, "fn:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "ft_x:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "depth:%s", m->con_name[c], NULL);
    bad |= add_col(t, &cap, "mode:%s", m->con_name[c], NULL);
  }
  if (m->ncontact) {
    bad |= add_col(t, &cap, "grf_x", NULL, NULL);
    bad |= add_col(t, &cap, "grf_y", NULL, NULL);
    bad |= add_col(t, &cap, "grf_z", NULL, NULL);
  }
  if (bad) {
    spr__err(err, errsz, "out of memory");
    spr_trace_close(t);
    return NULL;
  }
  t->f = fopen(path, "w");
  if (!t->f) {
    spr__err(err, errsz, "cannot write '%s': %s", path, strerror(errno));
    spr_trace_close(t);
    return NULL;
  }
  for (int i = 0; i < t->ncol; i++) fprintf(t->f, "%s%s", i ? "," : "", t->names[i]);
  fputc('\n', t->f);
  return t;
}

static void put(sprTrace* t, double v, int* first) {
  if (fprintf(t->f, *first ? "%.10g" : ",%.10g", v) < 0) t->io_error = 1;
  *first = 0;
}

sprStatus spr_trace_write(sprTrace* t, const sprModel* m, sprData* d) {
  if (!t || !m || !d || !t->f)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_trace_write: %s", !t || !t->f ? "the trace is NULL or closed" : "model or data is NULL");
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  int first = 1;
  put(t, d->time, &first);
  for (int k = 0; k < m->nq; k++) put(t, d->q[k], &first);
  for (int k = 0; k < m->nv; k++) put(t, d->qd[k], &first);
  double com[3], vcom[3];
  spr_com(m, d, com, vcom);
  sprEnergy e;
  spr_energy(m, d, &e);
  double top[] = {com[0], com[1], com[2], vcom[0], vcom[1], vcom[2], e.kinetic, e.gravity, e.elastic, e.total,
                  e.work_in, e.dissipated, e.residual};
  for (size_t k = 0; k < sizeof top / sizeof top[0]; k++) put(t, top[k], &first);
  for (int a = 0; a < m->nact; a++) {
    const sprActuatorTelemetry* q = &d->act[a];
    double v[] = {q->tau[0], q->tau_gearbox, q->tau_motor, q->tau_elastic, q->E_elastic, q->P_motor, q->P_dissipated};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) put(t, v[k], &first);
    for (int k = 0; k < m->act_plugin[a]->nextra; k++) put(t, q->extra[k], &first);
  }
  for (int c = 0; c < m->ncontact; c++) {
    put(t, d->con_fn[c], &first);
    put(t, d->con_force[3 * c], &first);
    put(t, d->con_depth[c], &first);
    put(t, d->con_mode[c], &first);
  }
  if (m->ncontact) {
    double F[3];
    spr_ground_reaction(m, d, SPR_NONE, F, NULL);
    for (int k = 0; k < 3; k++) put(t, F[k], &first);
  }
  if (fputc('\n', t->f) == EOF) t->io_error = 1;
  return t->io_error ? SPR_ERR_IO : SPR_OK;
}

sprStatus spr_trace_close(sprTrace* t) {
  if (!t) return SPR_OK;
  int bad = t->io_error;
  if (t->f && fclose(t->f) != 0) bad = 1;
  for (int i = 0; i < t->ncol; i++) free(t->names[i]);
  free(t->names);
  free(t);
  return bad ? SPR_ERR_IO : SPR_OK;
}

int spr_trace_ncolumns(const sprTrace* t) { return t ? t->ncol : 0; }

const char* spr_trace_column(const sprTrace* t, int i) { return t && i >= 0 && i < t->ncol ? t->names[i] : NULL; }
