/** @file
 * sprung — robots/biobiped1_tendons.h: BioBiped1's muscle-tendon units of seed 003 (set 1 and
 * set 2) for the generic "tendon" plugin, and the calibrated attachment-point table of its
 * knee and ankle levers. Values and their origin: docs/guide/robots.md,
 * "BioBiped1 tendon presets".
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MODELS_BIOBIPED1_TENDONS_H
#define SPRUNG_MODELS_BIOBIPED1_TENDONS_H

#include "../spec.h"

/// Attachment points (holes) of BioBiped1's tendon levers, numbered 1 .. SPR_BIOBIPED1_NATTACH.
#define SPR_BIOBIPED1_NATTACH 5

/// Distance of hole 1 .. SPR_BIOBIPED1_NATTACH from the joint axis, m; NAN if out of range.
/// Calibrated, not published (docs/guide/robots.md).
SPR_API double spr_biobiped1_attach_radius(int hole);

/// Set the parameters of a "tendon" actuator to a BioBiped1 muscle of seed 003: muscle "VAS"
/// (active knee extensor), "PL" (passive knee flexor), "SOL" (active ankle extensor) or "TA"
/// (passive ankle flexor); set 1 or 2. Sets k, active, sign, q0, geom (pulley), r (the hole's
/// radius, or the passive partners' 15 mm pulley), pretension 0, the active muscles' motor
/// pulley r_motor (20 mm) and (passive) hold 0; the motor, its gains, damping, target and hold
/// of the active muscles are left to the caller (gravity compensation is the robot's business).
/// Sign convention: one pitch sense, knee flexion and ankle plantarflexion negative
/// (docs/guide/robots.md, "Landing posture").
SPR_API sprStatus spr_biobiped1_tendon_preset(sprSpec* s, int actuator, const char* muscle, int set, char* err,
                                              size_t errsz);

#endif
