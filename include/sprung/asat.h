/** @file
 * sprung — asat.h: adjustable-stiffness artificial tendons (plugins "rasat", "lasat",
 * "olasat"): changing their setting during a run. (A controller that chooses the setting is a
 * model's, e.g. spr_olasat_offset in include/sprung/robots/olasat_controller.h.)
 *
 * The setting (RASAT: spring distance d [m]; LASAT: active-coil fraction lambda [-]; OLASAT:
 * offset a [m]) is the instance's first-order state s[0], with zero derivative: the
 * integrators keep it constant, and reset/copy cover it. The mechanisms adjust it only while the
 * tendon carries no load (the adjusters are non-back-drivable screws moved during swing), so
 * spr_asat_adjust() refuses a change while |tau_elastic| > the instance's adjust_tol. Writing
 * d->s directly is possible and bypasses that check; a change under load alters E_elastic by
 * work the energy ledger does not see.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_ASAT_H
#define SPRUNG_ASAT_H

#include "model.h"

/// Current setting of a rasat/lasat/olasat actuator in d; NAN if the actuator is none of them.
SPR_API double spr_asat_setting(const sprModel* m, const sprData* d, int actuator);

/// Change the setting between steps. Fails (SPR_ERR_INVALID, reason in d->error) if the actuator is
/// not an ASAT, if value is outside its travel (RASAT [0, d_max], LASAT (0, 1), OLASAT [0, a_max]),
/// or if the tendon is loaded at the current state (|tau_elastic| > adjust_tol): call it again
/// after a later step. On success the data is re-evaluated; *work (if not NULL) receives the
/// change of the tendon's elastic energy, J (0 when adjusted unloaded).
SPR_API sprStatus spr_asat_adjust(const sprModel* m, sprData* d, int actuator, double value, double* work);

#endif
