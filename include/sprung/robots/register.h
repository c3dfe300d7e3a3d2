/** @file
 * sprung — robots/register.h: what libsprung_models adds to the engine's registries.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MODELS_REGISTER_H
#define SPRUNG_MODELS_REGISTER_H

#include "../base.h"

/// Register the models' named contact presets with the engine (spr_contact_preset_register):
/// "biobiped" (spr_biobiped_contact) and "standard_man" (spr_standard_man_contact), so that a
/// URDF's preset="biobiped" resolves. Idempotent; the robot builders do not
/// need it (they use the functions directly). SPR_OK, or the engine's message in err.
SPR_API sprStatus spr_models_register(char* err, size_t errsz);

#endif
