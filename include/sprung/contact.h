/** @file
 * sprung — contact.h: compliant ground contact.
 *
 * Contact elements are points or spheres fixed on bodies, pressed against one ground plane
 * {p : n.p = height}. Each element has its own force law; forces are evaluated at the contact
 * point's true world velocity and applied at that point.
 *
 * Normal laws (d = penetration >= 0, dd = penetration rate, > 0 while sinking), clamped at 0:
 *   Kelvin-Voigt:  F = k d + c dd          (optionally damping only while dd > 0)
 *   Hunt-Crossley: F = k d^n + c d^n dd    (n = 1: damping proportional to penetration)
 * Friction laws (v = tangential slip velocity):
 *   stick-slip:  a stiction spring k_t and damper d_t anchored where sticking began; slips
 *                (Coulomb, mu_k) when the stiction force exceeds mu_s F; sticks again when
 *                |v| < v_trans. Mode and anchor are data, so reset and copy cover them.
 *   continuous:  mu(|v|) rises linearly to mu_s at v_trans, falls to mu_k at 1.5 v_trans
 *                (Simscape Contact Forces Library "Stick-Slip Continuous").
 *   coulomb:     regularised Coulomb, mu_k tanh(|v| / v_trans).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_CONTACT_H
#define SPRUNG_CONTACT_H

#include "spec.h"

/// Normal force law of a contact, clamped at zero (the ground never pulls).
typedef enum sprNormalLaw {
  SPR_NORMAL_KELVIN_VOIGT = 0,  ///< linear spring and damper, F = k d + c v
  SPR_NORMAL_HUNT_CROSSLEY = 1, ///< F = k d^n + c d^n v: damping grows with the penetration d
} sprNormalLaw;

/// Tangential friction law of a contact (docs/guide/contact-and-terrain.md gives each law).
typedef enum sprFrictionLaw {
  SPR_FRICTION_NONE = 0,       ///< frictionless
  SPR_FRICTION_STICK_SLIP = 1, ///< stiction spring-damper while sticking, Coulomb while slipping
  SPR_FRICTION_CONTINUOUS = 2, ///< mu rises linearly to mu_s at v_trans, falls to mu_k at 1.5 v_trans
  SPR_FRICTION_COULOMB = 3,    ///< Coulomb, regularised: mu_k tanh(|v| / v_trans)
} sprFrictionLaw;

/// Contact state of one element.
typedef enum sprContactMode { SPR_CONTACT_NONE = 0, SPR_CONTACT_STICK = 1, SPR_CONTACT_SLIP = 2 } sprContactMode;

/// Force-law parameters of a contact element. Fill with spr_contact_params_default() or spr_contact_preset().
typedef struct sprContactParams {
  sprNormalLaw normal;       ///< default Kelvin-Voigt
  double k;                  ///< normal stiffness: N/m (Kelvin-Voigt), N/m^n (Hunt-Crossley); > 0
  double c;                  ///< normal damping: N s/m (Kelvin-Voigt), N s/m^(n+1) (Hunt-Crossley); >= 0
  double n;                  ///< Hunt-Crossley exponent, >= 1; default 1
  int damp_compression_only; ///< Kelvin-Voigt: damping only while the penetration grows
  sprFrictionLaw friction;   ///< default none
  double mu_k;               ///< kinetic (sliding) friction coefficient, >= 0
  double mu_s;               ///< static friction coefficient, >= mu_k
  double v_trans;            ///< transition velocity, m/s, > 0 (see the laws above)
  double k_t;                ///< stiction spring, N/m (stick-slip)
  double d_t;                ///< stiction damper, N s/m (stick-slip)
} sprContactParams;

/// A contact element on a body. Fill with spr_contact_def_default().
typedef struct sprContactDef {
  const char* name;        ///< optional (default "<body>:c<i>"); copied
  int body;                ///< body id
  double pos[3];           ///< point, or sphere centre, in the body frame, m
  double radius;           ///< sphere radius, m; 0 = point
  sprContactParams params; ///< force laws of the element
} sprContactDef;

/// The ground plane {p : normal . p = height}. Default: z = 0, normal +z.
typedef struct sprGroundDef {
  double normal[3]; ///< unit normal pointing out of the ground (normalised on set)
  double height;    ///< plane offset along the normal, m
} sprGroundDef;

/// Defaults: Kelvin-Voigt with k = 1e4 N/m, c = 100 N s/m, n = 1; no friction (its parameters
/// preset to mu_k = 0.6, mu_s = 0.8, v_trans = 0.01 m/s, k_t = 1e4 N/m, d_t = 40 N s/m).
SPR_API sprContactParams spr_contact_params_default(void);
/// Defaults: a point (radius 0) at the body origin, body SPR_NONE (set it), spr_contact_params_default().
SPR_API sprContactDef spr_contact_def_default(void);
/// The plane z = 0 with normal +z.
SPR_API sprGroundDef spr_ground_def_default(void);
/// A ground with a slope: rises by angle (rad) towards +x, through the origin.
SPR_API sprGroundDef spr_ground_def_slope(double angle);

/// Named parameter sets, e.g. for the URDF attribute <sprung:contact preset="NAME"/>. The engine
/// itself registers none; libsprung_models registers its robots' sets in spr_models_register().
/// Registering a checked set under a new name (letters, digits, '_', '-'; < 64 characters) or
/// the identical set again succeeds; a different set under a taken name, an invalid set or a
/// full registry (64) fails with a message. The registry copies the set.
SPR_API sprStatus spr_contact_preset_register(const char* name, const sprContactParams* params, char* err,
                                              size_t errsz);
/// Copy the preset `name` into *out. SPR_ERR_INVALID (out untouched) for an unknown name.
SPR_API sprStatus spr_contact_preset(const char* name, sprContactParams* out);
/// Number of registered presets and the i-th name (NULL if out of range; valid for the process).
SPR_API int spr_contact_preset_count(void);
/// Name of the i-th registered preset, or NULL if i is out of range.
SPR_API const char* spr_contact_preset_name(int i);
/// Check a parameter set; returns SPR_ERR_INVALID and a message naming the parameter.
SPR_API sprStatus spr_contact_params_check(const sprContactParams* p, char* err, size_t errsz);
/// Set one parameter by name ("k", "c", "n", "mu_k", "mu_s", "v_trans", "k_t", "d_t",
/// "normal" = kelvin_voigt|hunt_crossley, "friction" = none|stick_slip|continuous|coulomb,
/// "damp_compression_only" = 0|1). Value is text so enumerations can be given by name.
SPR_API sprStatus spr_contact_params_set(sprContactParams* p, const char* key, const char* value, char* err,
                                         size_t errsz);

/// Add a contact element. Returns its id or SPR_NONE (spr_spec_error() names the parameter).
SPR_API int spr_spec_add_contact(sprSpec* s, const sprContactDef* def);
/// Number of contact elements in the spec.
SPR_API int spr_spec_contact_count(const sprSpec* s);
/// Modifiable contact element (NULL if out of range); valid until the next spr_spec_add_contact.
SPR_API sprContactDef* spr_spec_contact(sprSpec* s, int contact);
/// Set the ground plane (the normal is normalised).
SPR_API sprStatus spr_spec_set_ground(sprSpec* s, const sprGroundDef* def);

#endif
