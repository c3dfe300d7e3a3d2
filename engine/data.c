/* sprung — engine/data.c: per-run data: allocation, reset and copy. Everything the step loop
 * needs is allocated here, so stepping never allocates. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "contact_priv.h"
#include "sprung/xmacro.h"

// the dimension names of the array lists (sprung/xmacro.h, internal.h)
#define DIMS(m) \
  const size_t nbody = (size_t)(m)->nbody, nv = (size_t)(m)->nv, nq = (size_t)(m)->nq, nx = (size_t)(m)->nx, \
               ns = (size_t)(m)->ns, ncontact = (size_t)(m)->ncontact, nact = (size_t)(m)->nact

// zeroed; never a NULL pointer for an empty array (NULL means out of memory)
static void* calloc_n(size_t n, size_t size) { return calloc(n ? n : 1, size); }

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
  DIMS(m);
  const size_t narm = (size_t)m->priv->narm, npresc = (size_t)m->priv->npresc, nstamp = (size_t)m->priv->nstamp,
               ndynwork = spr__dyn_work_size(m);
  const int dense = m->priv->dense_minv; // the dense path's buffers (engine/step.c)
  const size_t nmfac = dense ? nv * nv : 0, ncrbw = dense ? spr__rnea_work_size(m) : 0, nmvec = dense ? nv : 0;
#define X(type, name, rows, cols) \
  if (!(d->name = calloc_n((rows) * (cols), sizeof(type)))) goto nomem;
  SPR_DATA_ARRAYS(X)
#undef X
#define X(name, rows, cols) \
  if (!(p->name = calloc_n((rows) * (cols), sizeof(double)))) goto nomem;
  SPR__DATA_PRIV_ARRAYS(X)
#undef X
  p->hyb = spr__hybrid_new(m);
  if (!p->hyb || spr__actuators_data_alloc(m, d)) goto nomem;
  if (m->priv->cgeom && !(p->cgeom = spr__geom_data_new(m, err, errsz))) {
    spr_data_free(d);
    return NULL;
  }
  if (spr_integrator_adaptive(m->opt.integrator) && !(p->sun = spr__sundials_new(m, err, errsz))) {
    spr_data_free(d);
    return NULL;
  }
  p->be_class = m->priv->backend;
  p->be = p->be_class->create(m, err, errsz);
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
#define X(type, name, rows, cols) free(d->name);
  SPR_DATA_ARRAYS(X)
#undef X
  if (p) {
#define X(name, rows, cols) free(p->name);
    SPR__DATA_PRIV_ARRAYS(X)
#undef X
    if (p->be) p->be_class->destroy(p->be);
    spr__sundials_free(p->sun);
    spr__hybrid_free(p->hyb);
    spr__actuators_data_free(p);
    spr__geom_data_free(p->cgeom);
    free(p);
  }
  free(d);
}

sprStatus spr_data_reset(const sprModel* m, sprData* d) {
  if (!m || !d) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_data_reset: model or data is NULL");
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
  if (p->cgeom) spr__geom_data_reset(m, p->cgeom);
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
  if (!m || !dst || !src) return SPR__FAIL(dst, SPR_ERR_INVALID, "spr_data_copy: model, destination or source is NULL");
  if (dst == src) return SPR_OK;
  DIMS(m);
  const size_t nstamp = (size_t)m->priv->nstamp;
  struct sprDataPriv *pd = dst->priv, *ps = src->priv;
  dst->time = src->time;
  dst->prescribed_residual = src->prescribed_residual;
  memcpy(dst->error, src->error, sizeof dst->error);
#define X(type, name, rows, cols) memcpy(dst->name, src->name, (rows) * (cols) * sizeof(type));
  SPR_DATA_ARRAYS(X)
#undef X
#define X(name, rows, cols) memcpy(pd->name, ps->name, (rows) * (cols) * sizeof(double));
  SPR__DATA_PRIV_STATE(X)
#undef X
  memcpy(pd->quad, ps->quad, sizeof pd->quad);
  pd->rates = ps->rates;
  pd->E0 = ps->E0;
  pd->have_E0 = ps->have_E0;
  spr__hybrid_copy(m, pd->hyb, ps->hyb);
  spr__actuators_data_copy(pd, ps);
  if (pd->cgeom && ps->cgeom) spr__geom_data_copy(m, pd->cgeom, ps->cgeom);
  // the cached evaluation is copied too; the backend is re-synchronised at the next evaluation
  pd->valid = ps->valid;
  pd->mfac_valid = 0; // scratch, not copied
  spr__sundials_invalidate(pd->sun);
  return SPR_OK;
}
