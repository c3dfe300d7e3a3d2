/* sprung — contact/contact_priv.h: the contact module's interface to the engine core, and the
 * only contact header the core includes: forces of plane contacts and of ODE-found geometry
 * contacts, stick-slip switching functions and transitions, reset and copy of the module's state,
 * and its share of the time-step suggestion. The module itself uses the engine's structures
 * (engine/internal.h) and shared utilities (engine/util.h), never the step's functions.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_CONTACT_PRIV_H
#define SPRUNG_CONTACT_PRIV_H

#include "internal.h"

// contact forces (contact/contact.c); update_modes applies the stick-slip transitions. 0, or -1
// with d->error set (a contact buffer overflow)
int spr__contact_compute(const sprModel* m, sprData* d, sprRates* r, int update_modes);
void spr__contact_reset(const sprModel* m, sprData* d);
// the force laws of one contact, shared by the plane fast path and the geometry module
// (anchor and vt_last: the stick-slip anchor and the slip velocity at the last mode update)
void spr__contact_law(const sprContactParams* p, double depth, const double* n, const double* pc, const double* v,
                      int* mode_io, double* anchor, double* vt_last, int update_modes, sprRates* r, double* quad_ground,
                      double* F, double* fn_out);
double spr__contact_law_frequency(const sprContactParams* p, double mass);
// plane contact c's sphere centre, the body's material point touching the plane and (v != NULL)
// that point's arm from the COM and velocity, at the evaluated poses (contact/contact.c)
void spr__contact_point(const sprModel* m, const sprData* d, int c, double* centre, double* pc, double* arm, double* v);
// contact c's stick-slip transition where its switching function is zero (an event's boundary
// case; contact/contact.c); 1 if the mode changed
int spr__contact_cross(const sprModel* m, sprData* d, int c);

// the geometry module (contact/collision.c): ODE finds contacts, the laws above push
void spr__geom_spec_free(struct sprGeomSpec* g);
int spr__geom_compile(const sprSpec* s, sprModel* m, const int* newidx, char* err, size_t errsz);
void spr__geom_model_free(struct sprGeomModel* g);
struct sprGeomData* spr__geom_data_new(const sprModel* m, char* err, size_t errsz);
void spr__geom_data_free(struct sprGeomData* g);
void spr__geom_data_reset(const sprModel* m, struct sprGeomData* g);
void spr__geom_data_copy(const sprModel* m, struct sprGeomData* dst, const struct sprGeomData* src);
int spr__geom_compute(const sprModel* m, sprData* d, sprRates* r, int update_modes);
void spr__geom_max_frequency(const sprModel* m, double* wmax, const char** which);
// the body of link geom `geom` (0 .. spr_model_geom_count - 1), or -1 (the trace's per-link columns)
int spr__geom_body(const sprModel* m, int geom);
// contact module's share of the time-step suggestion: the fastest contact vibration, rad/s
double spr__contact_max_frequency(const sprModel* m, const char** which);

// stick-slip switching function of contact c at the evaluated state (contact/contact_switch.c)
double spr__contact_switch(const sprModel* m, const sprData* d, int c);

#endif
