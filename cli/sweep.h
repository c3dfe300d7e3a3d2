/* sprung — cli/sweep.h: parameter sweeps over any sprung command (`sprung sweep SPEC`).
 *
 * A sweep is a declarative JSON file: which command, its fixed arguments, which options range
 * over which values, which metrics of the command's --json output to keep. Every point is one
 * run of the unchanged single command (`sprung COMMAND ARGS --json`, as a child process), so a
 * sweep row is that command's JSON, byte for byte, and a crash of one point is a recorded
 * failure, not the end of the sweep. Results go to one SQLite table (`runs`) that is committed
 * row by row: rerunning a sweep skips the points already recorded.
 *
 * The same engine serves the thread pool of `sprung sweep --jobs N` and the Open MPI driver
 * (`mpirun -n N sprung sweep SPEC`, cli/sweep_mpi.c): both hand out point indices and record
 * results through the functions below. */
#ifndef SPRUNG_CLI_SWEEP_H
#define SPRUNG_CLI_SWEEP_H

#include <stddef.h>

#define SWEEP_MAX_PARAMS 16
#define SWEEP_MAX_METRICS 64
#define SWEEP_MAX_ARGS 64
#define SWEEP_MAX_POINTS 1000000
#define SWEEP_KEY_MAX 16384         // a point key: 16 parameters, names and values JSON-escaped
#define SWEEP_DEFAULT_TIMEOUT 600.0 // s: a point's wall-time limit when the spec gives no "timeout"
#define SWEEP_MAX_TIMEOUT 2592000.0 // s (30 days)

/// sweep_parse flags: the sweep's own command line consented to code named by the spec
/// (`sprung sweep SPEC --allow-plugins`); without it a spec that names a shared object is refused.
enum { SWEEP_ALLOW_PLUGINS = 1 };

typedef struct SweepParam {
  char name[64];   // the command's option without "--", e.g. "height"
  char column[72]; // its column in the runs table ("p_height")
  int nvalues;     // grid values (after expanding ranges); 0 for a Latin-hypercube range
  char** values;   // (nvalues) the option's text, exactly as passed to the command
  int lhs;         // 1: sampled by the Latin hypercube over [lo, hi]
  int lhs_log;     // sample log10 uniformly
  double lo, hi;
} SweepParam;

typedef struct SweepMetric {
  char path[128];   // dotted path into the command's JSON: "peak_grf", "bounces.0.peak_grf"
  char column[136]; // "m_peak_grf", "m_bounces_0_peak_grf"
} SweepMetric;

typedef struct Sweep {
  char spec_path[1024];
  char* spec_text; // the file as read (kept for the database's record of the sweep)
  char command[32];
  int nargs;
  char* args[SWEEP_MAX_ARGS];
  int nparam;
  SweepParam param[SWEEP_MAX_PARAMS];
  int nmetric;
  SweepMetric metric[SWEEP_MAX_METRICS];
  int lhs_samples; // > 0: Latin hypercube design with this many points
  unsigned long long lhs_seed;
  char database[1024];            // path of the SQLite file
  char model_hash[17];            // FNV-1a of the command, its fixed args and every file they read, transitively
                                  // (sweep_define: also of the executable and the sprung libraries)
  double timeout_s;               // a point's wall-time limit (s), 0 = none ("timeout"; default SWEEP_DEFAULT_TIMEOUT)
  int max_points;                 // sweep_parse_spec: the largest design accepted (0 = SWEEP_MAX_POINTS)
  unsigned long long* point_hash; // sweep_hash_inputs: per point, model_hash and the files its values name
  int ninput;                     // sweep_hash_inputs: every file the points read (spec first), each once
  char** input;
  int cache; // sweep_define: records of another signature are dropped, not an error
  int npoint;
  char** point_values; // npoint x nparam option texts (row-major)
  int point_cap;       // sweep_add_point: rows allocated
  int own_values;      // the texts in point_values are the sweep's own (freed with it)
  const double* cost;  // NULL, or (npoint) each point's expected cost: sweep_execute starts the
                       // costliest first (ties in order), so the longest do not end the run alone
} Sweep;

/// Read and check a spec: unknown keys, empty ranges, bad designs are errors naming the key.
/// exe is the sprung executable used to check that the command accepts each parameter; flags
/// are SWEEP_ALLOW_PLUGINS or 0. Does not read the files the spec names (sweep_hash_inputs).
int sweep_load(Sweep* sw, const char* path, const char* exe, int flags, char* err, size_t errsz);
/// The same from text already read (MPI: rank 0 broadcasts the file).
int sweep_parse(Sweep* sw, const char* path, const char* text, const char* exe, int flags, char* err, size_t errsz);
/// The spec alone, with no process started and no file read (the fuzz target's entry): every
/// check of sweep_parse but whether the command has the parameters' options. sw->max_points
/// set beforehand (and kept) caps the design; memset sw to 0 otherwise.
int sweep_parse_spec(Sweep* sw, const char* path, const char* text, int flags, char* err, size_t errsz);
/// Does the command's --help text (help) document every parameter's option? 0, or -1 naming one.
int sweep_check_params(const Sweep* sw, const char* help, char* err, size_t errsz);
/// Hash what each point reads besides its parameters: every file named by the args or by a
/// parameter's values, and for a model (URDF) or terrain file every file it names in turn
/// (spr_spec_file). Fills model_hash, point_hash and input. 0, or -1 out of memory.
int sweep_hash_inputs(Sweep* sw, char* err, size_t errsz);
/// The input of the sweep (the spec, or a file in sw->input) that path names or is (the same
/// file by another name), or NULL: a database or export must not overwrite one.
const char* sweep_input_named(const Sweep* sw, const char* path);
/// Point i's input hash as 16 hex digits (model_hash before sweep_hash_inputs).
void sweep_point_hash(const Sweep* sw, int i, char out[17]);
void sweep_free(Sweep* sw);

/// The argv of point i's run (exe, command, fixed args, --name value ..., --json), NULL-ended;
/// strings point into sw. argv must hold SWEEP_MAX_ARGS + 2 * SWEEP_MAX_PARAMS + 4 entries.
void sweep_point_argv(const Sweep* sw, int i, const char* exe, char** argv);
/// A point's canonical key (JSON object of its parameters, written by the JSON writer, so two
/// different values never share a key), for resuming. n: SWEEP_KEY_MAX.
void sweep_point_key(const Sweep* sw, int i, char* out, size_t n);

/// One run's outcome.
typedef struct SweepResult {
  int ok;           // the command exited 0 and printed a JSON object
  int timed_out;    // killed (with its process group) after sw->timeout_s
  int exit_code;    // the child's exit status (128 + signal if killed)
  double wall_s;    // wall time of the child
  char* json;       // its standard output (malloc'd), or NULL
  char error[1024]; // on failure: the child's last stderr line, or why it did not run
} SweepResult;

/// Run point i as a child process and collect its output. Thread-safe.
void sweep_run_point(const Sweep* sw, int i, const char* exe, SweepResult* r);
void sweep_result_free(SweepResult* r);

/// A sweep defined in code rather than by a spec (the studies): the command names it (e.g.
/// "study seed003"), names are its parameters; the points follow with sweep_add_point. args
/// (may be NULL) are settings shared by every point, part of the sweep's identity. The identity
/// also covers this executable and the sprung libraries it loaded: the database is a cache, and
/// records made by another build are dropped and run again.
int sweep_define(Sweep* sw, const char* command, const char* database, int nparam, const char* const* names, int nargs,
                 const char* const* args, char* err, size_t errsz);
/// Append a point (nparam texts, copied); returns its index, or -1 when out of memory.
int sweep_add_point(Sweep* sw, const char* const* values);

/// Runs a point in this process: fill r (ok and a malloc'd JSON object, or an error); called
/// from several threads at once. Its wall time is measured by the caller.
typedef void (*SweepRunner)(const Sweep* sw, int i, void* user, SweepResult* r);

typedef struct SweepExec {
  int jobs;           // threads (>= 1)
  const char* exe;    // runner NULL: each point is `exe COMMAND ...` as a child process
  SweepRunner runner; // else the points run in this process
  void* user;
  int ran, skipped; // out: points run now, points found already recorded
  int stale;        // out: points rerun because a file they read changed
} SweepExec;

typedef struct SweepDb SweepDb;
/// Run every point not yet recorded in db, on x->jobs threads, recording each as it finishes.
/// 0; -1 (database error) or -2 (a metric missing from a run's JSON) with err set.
int sweep_execute(const Sweep* sw, SweepDb* db, SweepExec* x, char* err, size_t errsz);

/// The results database.
SweepDb* sweep_db_open(const Sweep* sw, char* err, size_t errsz);
/// 1 if point i is already recorded (ok, failed or timed out) with its current input hash, 2 if
/// it is recorded with another (a file it reads changed: run it again, its row is replaced), 0 if
/// not recorded, -1 on error.
int sweep_db_done(SweepDb* db, const Sweep* sw, int i);
/// Record point i (the metrics are taken from r->json); committed before it returns.
/// A metric absent from a successful run's JSON makes the row a failure naming it.
int sweep_db_record(SweepDb* db, const Sweep* sw, int i, SweepResult* r, char* err, size_t errsz);
/// Delete the rows of failed and timed-out points, so they run again.
int sweep_db_forget_failed(SweepDb* db);
/// Delete the rows of timed-out points only (`--retry-timeout`).
int sweep_db_forget_timeouts(SweepDb* db);
/// Rows with status "timeout".
int sweep_db_count_timeouts(SweepDb* db);
/// Read point i back: 1 and *json (malloc'd) if it ran fine, 0 and its error in error[n] if it
/// failed, -1 if it is not recorded (or the database cannot be read; error says which).
int sweep_db_fetch(SweepDb* db, const Sweep* sw, int i, char** json, char* error, size_t n);
int sweep_db_count_failed(SweepDb* db);
void sweep_db_close(SweepDb* db);

/// Progress on a terminal: done/total, rate, ETA, failures (nothing when stderr is not a tty).
typedef struct SweepProgress {
  int enabled, total, done, failed, skipped;
  double t0, last;
} SweepProgress;
void sweep_progress_start(SweepProgress* p, int total, int skipped);
void sweep_progress_update(SweepProgress* p, int ok);
void sweep_progress_end(SweepProgress* p);

/// The executable running now (/proc/self/exe), for the children.
int sweep_self_exe(char* out, size_t n);

#endif
