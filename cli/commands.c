/* sprung — cli/commands.c: the commands the models layer adds to `sprung`. */
#include "commands.h"
#include "sprung/robots/register.h"

static const CliCommand kModelCommands[] = {
    {"drop", "drop a BioBiped robot and print seed 003's rebound metrics", cmd_drop, help_drop},
    {"walk", "walk or run the seed 001 standard man with a compliant hip, knee or ankle", cmd_walk, help_walk},
    {"study", "rerun a source document's tables and figures (seed003, ...)", cmd_study, help_study},
};

// called once at start: also gives the engine the models' registry entries (contact presets
// such as preset="biobiped" in examples/urdf/biped7.urdf), so `sprung sim` can load them
const CliCommand* cli_model_commands(int* n) {
  char err[256];
  if (spr_models_register(err, sizeof err) != SPR_OK) cli_error("models: %s", err);
  *n = (int)(sizeof kModelCommands / sizeof kModelCommands[0]);
  return kModelCommands;
}
