/* sprung — cli/cli.h: shared pieces of the command-line tool. */
#ifndef SPRUNG_CLI_H
#define SPRUNG_CLI_H

#include <stdio.h>

#include "sprung/sprung.h"
#include "sprung/units.h"
#include "options.h"

typedef struct {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv); // argv[0] is the command name
  void (*help)(FILE* out);
} CliCommand;

// exit codes
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };
// the longest option value accepted (longer ones are refused, never cut)
#define CLI_MAX_ARG 400
// the most steps a run may take (a duration / time step beyond it is refused)
#define CLI_MAX_STEPS 1e9
// energy ledger: |residual| above this fraction of the run's energy scale (sim, drop: the peak
// mechanical energy; walk: the work put in) is a warning, and with --strict an error
#define CLI_LEDGER_TOLERANCE 0.05

void cli_error(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
// parse a number with optional unit (see units.h); prints an error naming the option on failure
int cli_number(const char* opt, const char* text, const char* unit, double* out);
// a whole number in [lo, hi], digits only (no unit, no sign but +); 0, or -1 with an error
int cli_count(const char* opt, const char* text, long lo, long hi, long* out);
// the steps a run of duration takes at step h: 1..CLI_MAX_STEPS, else -1 with an error
int cli_steps(double duration, double h, long* n);
// the energy ledger's verdict: a warning (0) or with strict an error (-1) when
// |residual| / scale > CLI_LEDGER_TOLERANCE; what names the scale
int cli_ledger_check(const char* what, double residual, double scale, int strict);
// 1 if both paths name the same existing file
int cli_same_file(const char* a, const char* b);
// refuse outputs that are an input, a directory, or named twice; 0, or -1 with an error
int cli_check_outputs(const char* const* outs, int nout, const char* const* ins, int nin);
// the same against ins and every file the spec was read from (spr_spec_file: the URDF, its
// meshes, terrain files and the CSVs and meshes they name); s may be NULL. Call it before the
// spec is freed and before anything is written.
int cli_check_outputs_spec(const char* const* outs, int nout, const sprSpec* s, const char* const* ins, int nin);
// the same for a command whose model is built in code: the terrain files named on the command
// line and the files they name (loaded into a scratch spec for the list), and ins
int cli_check_outputs_terrain(const char* const* outs, int nout, const char* const* terrain, int nterrain,
                              const char* const* ins, int nin);

// The model group, for commands that load a URDF: --root TYPE, --contact MODE, --set COORD.q=V /
// COORD.qd=V, --actuator J:P:k=v,..., --plugin PATH, --allow-plugins, --contact-param KEY=VALUE,
// --terrain FILE, --collision-geoms, --contact-capacity N and the URDF reader's --fix-inertia,
// --package-path, --no-meshes. Fill urdf with spr_urdf_options_default() first.
typedef struct {
  int nset;
  const char* set[64];
  int nact;
  const char* act[64];
  int ncparam;
  const char* cparam[32];
  int nterrain;
  const char* terrain[8]; // --terrain FILE (terrain files, in order)
  int capacity;           // --contact-capacity N (0: the model's)
  int backend;            // --backend bullet|native (-1: the model's; fill with -1 first)
  int collision;          // --collision-geoms: --contact collision (cli_model_urdf_options applies it)
  sprUrdfOptions urdf;    // --root, --contact, --allow-plugins, --fix-inertia, --package-path, --no-meshes
                          // (the command sets urdf.strict from its --strict)
} ModelEdits;
extern const CliOpt cli_model_group[];
// --backend bullet|native, the one row every command that builds a model shares: into the int
// (a sprBackendType; ModelEdits: -1 keeps the model's) at the group's offset
extern const CliOpt cli_backend_group[];
// the URDF reader's options of the model group: urdf, with --collision-geoms and --strict applied
sprUrdfOptions cli_model_urdf_options(const ModelEdits* e, int strict);
// apply --actuator, --terrain, --contact-capacity and --contact-param edits to
// a spec; 0 on success
int cli_apply_spec_edits(sprSpec* s, const ModelEdits* e);
// apply --set edits to the spec's initial state; 0 on success
int cli_apply_state_edits(sprSpec* s, const ModelEdits* e);
// --contact-param KEY=VALUE onto one set of contact parameters; 0, or -1 after an error
int cli_contact_param(sprContactParams* cp, const char* kv);

// The integrator group: --integrator NAME, --rtol X, --atol X. Fields the user did not give stay
// as they are (fill from the command's defaults first); given says whether --integrator was.
typedef struct {
  sprIntegrator integrator;
  double rtol, atol;
  int given;
} CliIntegrator;
extern const CliOpt cli_integrator_group[];

// The run-output group of sim, drop and walk: --poses, --animate FILE.html, --json, --strict.
typedef struct {
  const char* animate;
  int poses, json, strict;
} CliRunOutputs;
extern const CliOpt cli_run_output_group[];

// What a long run prints while it runs, for sim and drop MODEL.urdf: --quiet, --progress.
typedef struct {
  int quiet, progress;
} CliFeedback;
extern const CliOpt cli_feedback_group[];

// Progress of a long run on stderr: before the run its step and step count (unless quiet); then,
// on a terminal (or forced), once the run is planned to take more than 10 s of wall time, a line
// a second with the simulated time and an estimate of the time left.
typedef struct {
  int forced, quiet; // --progress; --quiet (or JSON on stdout)
  double duration;   // s, simulated time of the run
  const char* what;
  int active, shown;
  double wall0, sim0, next;
} CliProgress;
void cli_progress_start(CliProgress* p, const char* what, const sprModel* m, const sprData* d);
void cli_progress_tick(CliProgress* p, double t);
void cli_progress_end(CliProgress* p);

// the engine's commands (cli/)
int cmd_sim(int argc, char** argv);
void help_sim(FILE* out);
int cmd_plugins(int argc, char** argv);
void help_plugins(FILE* out);
int cmd_view(int argc, char** argv);
void help_view(FILE* out);
int cmd_sweep(int argc, char** argv);
void help_sweep(FILE* out);
// the models layer's commands (cli/commands.c): drop, walk, study
#define CLI_MAX_MODEL_COMMANDS 16
const CliCommand* cli_model_commands(int* n);

double cli_wall_seconds(void);
/// Recorders keep parallel columns of samples: make room for sample n in each of cols[0..ncol)
/// (capacity *cap, doubled when full). 0, or -1 when out of memory (the columns stay valid).
int cli_columns_grow(double** const* cols, int ncol, int n, int* cap);
/// Open DIR/NAME for writing (the path goes into path[n]), under a temporary name beside it; on
/// failure says which file and why and returns NULL.
FILE* cli_open_out(char* path, size_t n, const char* dir, const char* name);
/// Close a file from cli_open_out and give it its name; on a write error says which file and
/// why, removes the temporary and leaves any existing file as it was. 0, or -1.
int cli_close_out(FILE* f, const char* path);
/// Close a file from cli_open_out and drop it: the file at its path is left as it was.
void cli_abort_out(FILE* f);
/// Say that PATH could not be written; returns CLI_FAIL.
int cli_write_failed(const char* path);
/// Free the columns and set them to NULL.
void cli_columns_free(double** const* cols, int ncol);
/// `sprung sim --json`: one JSON object (model, integrator, dt s, t_end s, steps, q and qd by
/// coordinate name, the energy ledger at the end in J, the largest |residual| of the run in J,
/// the peak energy in J and their ratio, wall time s). Numbers keep every bit; NAN is null.
void cli_sim_json(FILE* f, const sprModel* m, sprData* d, long steps, double max_residual, double peak_energy,
                  double wall_s, double peak_grf);

#endif
