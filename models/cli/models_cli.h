/* sprung — models/cli/models_cli.h: the commands of the models layer (drop, walk, study) and
 * the studies they run. They use the CLI's shared pieces (cli/cli.h) and libsprung_models. */
#ifndef SPRUNG_MODELS_CLI_H
#define SPRUNG_MODELS_CLI_H

#include "cli.h"

int cmd_drop(int argc, char** argv);
void help_drop(FILE* out);
int cmd_walk(int argc, char** argv);
void help_walk(FILE* out);
int cmd_study(int argc, char** argv);
void help_study(FILE* out);
int study_seed000(int argc, char** argv);
int study_seed001(int argc, char** argv);
int study_seed002(int argc, char** argv);
int study_seed003(int argc, char** argv);

#endif
