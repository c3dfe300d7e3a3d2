/* sprung — engine/data.c: per-run data: allocation, reset and copy. Everything the step loop
 * needs is allocated here, so stepping never allocates. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

typedef struct {
  double** ptr;
  size_t n;
} Block;

sprData* spr_data_new(const sprModel* m, char* err, size_t errsz) {
  if (!m) {
    spr__err(err, errsz, "model is NULL");
    return NULL;
  }
  sprData* d = calloc(1, sizeof *d);
  struct sprDataPriv* p = d ? calloc(1, sizeof *p) : NULL;
  if (!d || !p) {
    free(d);
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  d->priv = p;
  const size_t nb = (size_t)m->nbody, nv = (size_t)m->nv, nq = (size_t)m->nq, nx = (size_t)m->nx,
               ns = (size_t)m->ns, nc = (size_t)m->ncontact, narm = (size_t)m->priv->narm;
  Block blocks[] = {
      {&d->q, nq}, {&d->qd, nv}, {&d->qdd, nv}, {&d->x, nx}, {&d->xd, nx}, {&d->xdd, nx}, {&d->s, ns},
      {&d->sd, ns}, {&d->qfrc_applied, nv}, {&d->xfrc_applied, 6 * nb}, {&d->qfrc_passive, nv},
      {&d->qfrc_actuator, nv}, {&d->qfrc_prescribed, nv}, {&d->body_xpos, 3 * nb}, {&d->body_xrot, 9 * nb}, {&d->body_xcom, 3 * nb},
      {&d->body_omega, 3 * nb}, {&d->body_vcom, 3 * nb}, {&d->con_depth, nc}, {&d->con_point, 3 * nc},
      {&d->con_force, 3 * nc}, {&d->con_fn, nc}, {&p->xfrc, 6 * nb}, {&p->tau, nv}, {&p->minv, narm * nv},
      {&p->armA, narm * narm}, {&p->army, narm}, {&p->pW, (size_t)m->priv->npresc * nv},
      {&p->pA, (size_t)m->priv->npresc * m->priv->npresc}, {&p->pb, (size_t)m->priv->npresc}, {&p->con_anchor, 3 * nc}, {&p->q0, nq}, {&p->qd0, nv},
      {&p->x0, nx}, {&p->xd0, nx}, {&p->s0, ns}, {&p->kqd, 4 * nv}, {&p->kqdd, 4 * nv}, {&p->kxd, 4 * nx},
      {&p->kxdd, 4 * nx}, {&p->ksd, 4 * ns}, {&p->stamp, (size_t)m->priv->nstamp},
  };
  for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; i++) {
    *blocks[i].ptr = calloc(blocks[i].n ? blocks[i].n : 1, sizeof(double));
    if (!*blocks[i].ptr) goto nomem;
  }
  d->con_mode = calloc(nc ? nc : 1, sizeof(int));
  d->act = calloc(m->nact ? (size_t)m->nact : 1, sizeof(sprActuatorTelemetry));
  p->hyb = spr__hybrid_new(m);
  if (!d->con_mode || !d->act || !p->hyb) goto nomem;
  if (spr_integrator_adaptive(m->opt.integrator) && !(p->sun = spr__sundials_new(m, err, errsz))) {
    spr_data_free(d);
    return NULL;
  }
  p->be = m->priv->backend->create(m, err, errsz);
  if (!p->be) {
    spr_data_free(d);
    return NULL;
  }
  if (spr_data_reset(m, d) != SPR_OK) {
    spr__err(err, errsz, "%s", d->error);
    spr_data_free(d);
    return NULL;
  }
  return d;

nomem:
  spr__err(err, errsz, "out of memory");
  spr_data_free(d);
  return NULL;
}

void spr_data_free(sprData* d) {
  if (!d) return;
  struct sprDataPriv* p = d->priv;
  double* arrays[] = {d->q, d->qd, d->qdd, d->x, d->xd, d->xdd, d->s, d->sd, d->qfrc_applied, d->xfrc_applied,
                      d->qfrc_passive, d->qfrc_actuator, d->qfrc_prescribed, d->body_xpos, d->body_xrot, d->body_xcom, d->body_omega,
                      d->body_vcom, d->con_depth, d->con_point, d->con_force, d->con_fn};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) free(arrays[i]);
  free(d->con_mode);
  free(d->act);
  if (p) {
    double* parr[] = {p->xfrc, p->tau, p->minv, p->armA, p->army, p->pW, p->pA, p->pb, p->con_anchor, p->q0, p->qd0, p->x0, p->xd0,
                      p->s0, p->kqd, p->kqdd, p->kxd, p->kxdd, p->ksd, p->stamp};
    for (size_t i = 0; i < sizeof parr / sizeof parr[0]; i++) free(parr[i]);
    if (p->be) spr__bullet_backend.destroy(p->be);
    spr__sundials_free(p->sun);
    spr__hybrid_free(p->hyb);
    free(p);
  }
  free(d);
}

sprStatus spr_data_reset(const sprModel* m, sprData* d) {
  if (!m || !d) return SPR_ERR_INVALID;
  struct sprDataPriv* p = d->priv;
  d->time = 0;
  d->error[0] = 0;
  memcpy(d->q, m->q0, (size_t)m->nq * sizeof(double));
  memcpy(d->qd, m->qd0, (size_t)m->nv * sizeof(double));
  memset(d->qfrc_applied, 0, (size_t)m->nv * sizeof(double));
  memset(d->xfrc_applied, 0, (size_t)6 * m->nbody * sizeof(double));
  memset(p->quad, 0, sizeof p->quad);
  spr__hybrid_reset(p->hyb);
  spr__contact_reset(m, d);
  char msg[256];
  if (spr__actuators_init(m, d, msg, sizeof msg)) {
    snprintf(d->error, sizeof d->error, "%s", msg);
    return SPR_ERR_PLUGIN;
  }
  p->valid = 0;
  p->have_E0 = 0;
  spr__sundials_invalidate(p->sun);
  sprStatus st = spr__evaluate(m, d, 1);
  if (st != SPR_OK) return st;
  sprEnergy e;
  spr_energy(m, d, &e);
  p->E0 = e.total;
  p->have_E0 = 1;
  return SPR_OK;
}

sprStatus spr_data_copy(const sprModel* m, sprData* dst, const sprData* src) {
  if (!m || !dst || !src) return SPR_ERR_INVALID;
  if (dst == src) return SPR_OK;
  const size_t nb = (size_t)m->nbody, nv = (size_t)m->nv, nq = (size_t)m->nq, nx = (size_t)m->nx,
               ns = (size_t)m->ns, nc = (size_t)m->ncontact;
  struct sprDataPriv *pd = dst->priv, *ps = src->priv;
#define CP(field, n) memcpy(dst->field, src->field, (n) * sizeof(*dst->field))
  dst->time = src->time;
  CP(q, nq); CP(qd, nv); CP(qdd, nv); CP(x, nx); CP(xd, nx); CP(xdd, nx); CP(s, ns); CP(sd, ns);
  CP(qfrc_applied, nv); CP(xfrc_applied, 6 * nb); CP(qfrc_passive, nv); CP(qfrc_actuator, nv);
  CP(qfrc_prescribed, nv);
  dst->prescribed_residual = src->prescribed_residual;
  CP(body_xpos, 3 * nb); CP(body_xrot, 9 * nb); CP(body_xcom, 3 * nb); CP(body_omega, 3 * nb); CP(body_vcom, 3 * nb);
  CP(con_depth, nc); CP(con_point, 3 * nc); CP(con_force, 3 * nc); CP(con_fn, nc); CP(con_mode, nc);
  CP(act, (size_t)m->nact);
  CP(error, sizeof dst->error);
#undef CP
  memcpy(pd->con_anchor, ps->con_anchor, 3 * nc * sizeof(double));
  memcpy(pd->stamp, ps->stamp, (size_t)m->priv->nstamp * sizeof(double));
  memcpy(pd->quad, ps->quad, sizeof pd->quad);
  pd->rates = ps->rates;
  pd->E0 = ps->E0;
  pd->have_E0 = ps->have_E0;
  spr__hybrid_copy(m, pd->hyb, ps->hyb);
  // the cached evaluation is copied too; the backend is re-synchronised at the next evaluation
  pd->valid = ps->valid;
  spr__sundials_invalidate(pd->sun);
  return SPR_OK;
}
