/* sprung — engine/sundials_vector.h: the library's own serial N_Vector for ARKODE
 * (engine/sundials_vector.c: why, and how it keeps NVECTOR_SERIAL's results bit for bit). */
#ifndef SPRUNG_SUNDIALS_VECTOR_H
#define SPRUNG_SUNDIALS_VECTOR_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

/// A vector of n doubles (uninitialised), or NULL when out of memory. Free with N_VDestroy.
N_Vector spr__nvector_new(sunindextype n, SUNContext ctx);

#endif
