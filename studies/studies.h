/* sprung — studies/studies.h: the four paper studies that `sprung study` runs (studies/cmd_study.c
 * dispatches to them). Each reruns a source document's tables and figures and prints its findings.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_STUDIES_H
#define SPRUNG_STUDIES_H

#include "commands.h"

// the options every study shares (studies/cmd_study.c): --out DIR and --backend NAME, and for the
// studies that run many simulations --jobs N, --fresh and --pdf single|double (which calls
// cli_study_pdf)
typedef struct {
  const char* dir;
  int jobs, fresh;
  int backend; // a sprBackendType, every model of the study (0: bullet)
} StudyCommon;
extern const CliOpt study_out_group[];
extern const CliOpt study_runs_group[];
// each study's option table (for `sprung study --help`)
extern const CliSpec study_seed000_spec, study_seed001_spec, study_seed002_spec, study_seed003_spec;

int study_seed000(int argc, char** argv);
int study_seed001(int argc, char** argv);
int study_seed002(int argc, char** argv);
int study_seed003(int argc, char** argv);
/// `study seed003 --sensitivity`: seed 003's unpublished choices (all, or the one named `only`)
/// over their values against the default model base; critical: also the critical heights.
int study_seed003_sensitivity(const sprBioBipedParams* base, const char* dir, const char* only, int critical, int fresh,
                              int jobs);
/// `study seed003 --damping`: one stretch-proportional spring damping fitted per actuation type
/// (tendons on Table IV's Set 2, the b-SEA on Table III's 1 x 87) and tested on the held-out cases.
int study_seed003_damping(const sprBioBipedParams* base, const char* dir);
/// `study seed003 --masses`: the thigh and shank masses fitted to Table II's knee and hip lever
/// arms (its 0.05 and 0.15 m rows), tested on its 0.10 m row and Table III's hip torques
int study_seed003_masses(const sprBioBipedParams* base, const char* dir);

#endif
