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
  char database[1024]; // path of the SQLite file
  char model_hash[17]; // FNV-1a of the command, its fixed args and every file they name
                       // (sweep_define: also of the executable and the sprung libraries)
  int cache;           // sweep_define: records of another signature are dropped, not an error
  int npoint;
  char** point_values; // npoint x nparam option texts (row-major)
  int point_cap;       // sweep_add_point: rows allocated
  int own_values;      // the texts in point_values are the sweep's own (freed with it)
} Sweep;

/// Read and check a spec: unknown keys, empty ranges, bad designs are errors naming the key.
/// exe is the sprung executable used to check that the command accepts each parameter.
int sweep_load(Sweep* sw, const char* path, const char* exe, char* err, size_t errsz);
/// The same from text already read (MPI: rank 0 broadcasts the file).
int sweep_parse(Sweep* sw, const char* path, const char* text, const char* exe, char* err, size_t errsz);
void sweep_free(Sweep* sw);

/// The argv of point i's run (exe, command, fixed args, --name value ..., --json), NULL-ended;
/// strings point into sw. argv must hold SWEEP_MAX_ARGS + 2 * SWEEP_MAX_PARAMS + 4 entries.
void sweep_point_argv(const Sweep* sw, int i, const char* exe, char** argv);
/// A point's canonical key (JSON object of its parameters), for resuming.
void sweep_point_key(const Sweep* sw, int i, char* out, size_t n);

/// One run's outcome.
typedef struct SweepResult {
  int ok;           // the command exited 0 and printed a JSON object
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
} SweepExec;

typedef struct SweepDb SweepDb;
/// Run every point not yet recorded in db, on x->jobs threads, recording each as it finishes.
/// 0; -1 (database error) or -2 (a metric missing from a run's JSON) with err set.
int sweep_execute(const Sweep* sw, SweepDb* db, SweepExec* x, char* err, size_t errsz);

/// The results database.
SweepDb* sweep_db_open(const Sweep* sw, char* err, size_t errsz);
/// 1 if point i is already recorded (ok or failed), 0 if not, -1 on error.
int sweep_db_done(SweepDb* db, const Sweep* sw, int i);
/// Record point i (the metrics are taken from r->json); committed before it returns.
/// A metric absent from a successful run's JSON makes the row a failure naming it.
int sweep_db_record(SweepDb* db, const Sweep* sw, int i, SweepResult* r, char* err, size_t errsz);
/// Delete the rows of failed points, so they run again. Failed rows in all (after a run).
int sweep_db_forget_failed(SweepDb* db);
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
