/* sprung — robots/register.c: the models layer's entries in the engine's registries
 * (include/sprung/robots/register.h). */
#include "sprung/robots/register.h"

#include "sprung/contact.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"

sprStatus spr_models_register(char* err, size_t errsz) {
  const struct {
    const char* name;
    sprContactParams p;
  } presets[] = {{"biobiped", spr_biobiped_contact()}, {"standard_man", spr_standard_man_contact()}};
  for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
    // registering the identical set again succeeds, so no once-guard is needed
    sprStatus st = spr_contact_preset_register(presets[i].name, &presets[i].p, err, errsz);
    if (st != SPR_OK) return st;
  }
  return SPR_OK;
}
