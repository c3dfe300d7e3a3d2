/* sprung — cli/cmd_sweep.c: `sprung sweep SPEC`: a parameter sweep over any command with --json
 * output, on a thread pool (--jobs) or, under mpirun, on Open MPI ranks (cli/sweep_mpi.c). */
#include <errno.h>
#include <limits.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "sweep.h"
#include "sweep_export.h"

typedef struct {
  const char *spec, *db, *csv, *plot, *x, *y, *by;
  int jobs, retry, retry_timeout, list, allow_plugins;
} SweepArgs;

static const CliOpt kSweepOpts[] = {
    {.name = "--jobs",
     .kind = CLI_OPT_INT,
     .off = offsetof(SweepArgs, jobs),
     .meta = "N",
     .lo = 1,
     .hi = 1024,
     .help = "simultaneous runs",
     .dflt = "every core"},
    {.name = "--db",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, db),
     .meta = "FILE",
     .help = "the database (overrides the spec's)"},
    {.name = "--retry-failed",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(SweepArgs, retry),
     .help = "run again the points recorded as failed or timed out"},
    {.name = "--retry-timeout",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(SweepArgs, retry_timeout),
     .help = "run again the points recorded as timed out (e.g. after raising \"timeout\"); a plain rerun keeps them"},
    {.name = "--allow-plugins",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(SweepArgs, allow_plugins),
     .help = "let the spec's points load code (--plugin, --allow-plugins in its args or parameters): only for "
             "specs and models you trust"},
    {.name = "--list",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(SweepArgs, list),
     .help = "print the points' command lines and exit"},
    {.name = "--csv",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, csv),
     .meta = "FILE.csv",
     .help = "then write the recorded runs (every ok row's p_* parameters and m_* metrics) as CSV"},
    {.name = "--plot",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, plot),
     .meta = "FILE.svg|pdf",
     .help = "then plot --y against --x from the recorded runs, one line per value of --by"},
    {.name = "--x",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, x),
     .meta = "NAME",
     .help = "the plot's x: a parameter or metric name (e.g. height)"},
    {.name = "--y",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, y),
     .meta = "NAME",
     .help = "the plot's y: a parameter or metric name (e.g. peak_grf)"},
    {.name = "--by",
     .kind = CLI_OPT_STRING,
     .off = offsetof(SweepArgs, by),
     .meta = "NAME",
     .help = "one line per value of this parameter or metric (at most 24)"},
    {.name = NULL}};

static const CliSpec kSweep = {
    .name = "sweep",
    .usage =
        "usage: sprung sweep SPEC.json [--jobs N] [--db FILE] [--retry-failed] [--retry-timeout] [--list]\n"
        "                         [--allow-plugins]\n"
        "                         [--csv FILE.csv] [--plot FILE.svg|pdf --x X --y Y [--by Z]]",
    .about =
        "Run one command over a set of parameter values and record every run in SQLite. SPEC is\n"
        "a JSON object:\n"
        "  {\"command\": \"drop\",                       any sprung command with --json output\n"
        "   \"args\": [\"--variant\", \"bsea\"],           fixed arguments\n"
        "   \"parameters\": {\"height\": [0.05, 0.1],    options to vary: a list of values,\n"
        "                  \"stiffness-scale\": {\"linspace\": [1, 20, 4]},   or linspace/logspace\n"
        "                  \"k\": {\"range\": [10, 90]}},  (range/log_range: Latin hypercube)\n"
        "   \"design\": \"grid\",                          or {\"latin_hypercube\": {\"samples\": N, \"seed\": S}}\n"
        "   \"metrics\": [\"peak_grf\", \"bounces.0.energy_restitution\"],  keys of the command's JSON\n"
        "   \"database\": \"sweep.db\",                    relative to SPEC (default SPEC's name .db)\n"
        "   \"timeout\": 600}                            a point's wall-time limit, s (default 600; 0: none)\n"
        "Every point runs `sprung COMMAND ARGS --NAME VALUE ... --json` as its own process, so a row\n"
        "holds exactly what the single command prints (column json) and a failing point records its\n"
        "error while the sweep goes on. Table `runs`: point, key, p_<parameter>..., m_<metric>...,\n"
        "status (ok|failed|timeout), error, exit_code, wall_s, version, model_hash, json, finished.\n"
        "Rows are committed one by one: rerunning a sweep skips the points already recorded, except\n"
        "those whose files (the models, meshes and terrain files they read) changed since.",
    .opts = kSweepOpts,
    .positional = "SPEC",
    .pos_off = offsetof(SweepArgs, spec),
    .epilog =
        "Under Open MPI (`mpirun -n N sprung sweep SPEC`) rank 0 hands out points and writes the\n"
        "database, the other ranks run them; only rank 0 needs the database's folder, the spec is\n"
        "sent to every rank. The exit code is 0 when every point is recorded and none failed, 1 when\n"
        "some failed (their errors are in the table), 2 for a bad spec or option.\n",
};

void help_sweep(FILE* out) { cli_help(&kSweep, out); }

// Under mpirun, hand over to the MPI driver beside this executable (the plain CLI does not
// link Open MPI, so single runs stay light).
static int under_mpi(void) {
  const char* n = getenv("OMPI_COMM_WORLD_SIZE");
  if (!n) n = getenv("PMI_SIZE");
  return n && atoi(n) > 1;
}

int cmd_sweep(int argc, char** argv) {
  long nproc = sysconf(_SC_NPROCESSORS_ONLN);
  SweepArgs a = {.jobs = nproc < 1 ? 1 : nproc > 1024 ? 1024 : (int)nproc};
  const int pr = cli_parse(&kSweep, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  const char *spec = a.spec, *dbpath = a.db;
  const int jobs = a.jobs, retry = a.retry, list = a.list;
  if (!spec) {
    cli_error("sweep: no SPEC given (see sprung sweep --help)");
    return CLI_USAGE;
  }
  if (a.plot && (!a.x || !a.y)) {
    cli_error("sweep --plot needs --x NAME and --y NAME (a parameter or metric each)");
    return CLI_USAGE;
  }
  if ((a.x || a.y || a.by) && !a.plot) {
    cli_error("sweep: --x, --y and --by go with --plot FILE.svg|pdf");
    return CLI_USAGE;
  }
  if (a.plot && cli_plot_check(a.plot)) return CLI_USAGE;
  char exe[PATH_MAX];
  if (sweep_self_exe(exe, sizeof exe)) {
    cli_error("sweep: cannot find the sprung executable (/proc/self/exe)");
    return CLI_FAIL;
  }
  if (under_mpi()) {
    char drv[PATH_MAX + 32];
    const char* slash = strrchr(exe, '/');
    snprintf(drv, sizeof drv, "%.*s/sprung-sweep-mpi", (int)(slash ? slash - exe : 0), exe);
    setenv("SPRUNG_EXE", exe, 1);
    argv[0] = drv;
    execv(drv, argv);
    cli_error(
        "sweep: running under MPI, but the MPI driver '%s' cannot be started (%s): build sprung with "
        "Open MPI (Debian libopenmpi-dev)",
        drv, strerror(errno));
    return CLI_FAIL;
  }
  Sweep sw;
  char err[2048];
  err[0] = 0;
  if (sweep_load(&sw, spec, exe, a.allow_plugins ? SWEEP_ALLOW_PLUGINS : 0, err, sizeof err)) {
    cli_error("%s", err);
    sweep_free(&sw);
    return CLI_USAGE;
  }
  if (dbpath) snprintf(sw.database, sizeof sw.database, "%s", dbpath);
  if (list) {
    char* av[SWEEP_MAX_ARGS + 2 * SWEEP_MAX_PARAMS + 4];
    for (int i = 0; i < sw.npoint; i++) {
      sweep_point_argv(&sw, i, "sprung", av);
      for (int k = 0; av[k]; k++) printf("%s%s", k ? " " : "", av[k]);
      putchar('\n');
    }
    sweep_free(&sw);
    return CLI_OK;
  }
  if (sweep_hash_inputs(&sw, err, sizeof err)) {
    cli_error("%s", err);
    sweep_free(&sw);
    return CLI_FAIL;
  }
  // no output may be an input: the spec, every file a point reads (its models' meshes and
  // terrain CSVs too) and every argument a point is given (so a point cannot write the database)
  {
    const char* outs[3] = {sw.database, a.csv, a.plot};
    int nin = 0;
    const char** ins = malloc(sizeof *ins * (size_t)(sw.ninput + sw.nargs + 1));
    if (!ins) {
      cli_error("out of memory");
      sweep_free(&sw);
      return CLI_FAIL;
    }
    for (int k = 0; k < sw.ninput; k++) ins[nin++] = sw.input[k];
    for (int k = 0; k < sw.nargs; k++) ins[nin++] = sw.args[k];
    int bad = cli_check_outputs(outs, 3, ins, nin);
    for (int j = 0; j < sw.nparam && !bad; j++)
      bad = cli_check_outputs(outs, 3, (const char* const*)sw.param[j].values, sw.param[j].nvalues);
    free(ins);
    if (bad) {
      sweep_free(&sw);
      return CLI_USAGE;
    }
  }
  SweepDb* db = sweep_db_open(&sw, err, sizeof err);
  if (!db) {
    cli_error("%s", err);
    sweep_free(&sw);
    return CLI_FAIL;
  }
  if (retry) sweep_db_forget_failed(db);
  if (a.retry_timeout) sweep_db_forget_timeouts(db);
  SweepExec x = {.jobs = jobs, .exe = exe};
  int rc = CLI_OK, fatal = sweep_execute(&sw, db, &x, err, sizeof err);
  if (fatal) {
    cli_error("%s", err);
    rc = fatal == -2 ? CLI_USAGE : CLI_FAIL;
  } else {
    int failed = sweep_db_count_failed(db), timeouts = sweep_db_count_timeouts(db);
    if (x.stale > 0) printf("sweep %s: %d recorded points read files that changed since: run again\n", spec, x.stale);
    printf("sweep %s: %d points, %d run now, %d already recorded, %d failed in all; results in %s (table runs)\n", spec,
           sw.npoint, x.ran, x.skipped, failed, sw.database);
    if (timeouts > 0)
      printf("sweep %s: %d of the failed points timed out (limit %g s; --retry-timeout runs them again)\n", spec,
             timeouts, sw.timeout_s);
    if (failed > 0) rc = CLI_FAIL;
  }
  sweep_db_close(db);
  // the recorded rows, as the user asked for them (also after failed points: the ok rows)
  if (!fatal && a.csv) {
    if (sweep_export_csv(sw.database, a.csv, err, sizeof err)) {
      cli_error("--csv: %s", err);
      rc = CLI_FAIL;
    } else {
      printf("csv         %s\n", a.csv);
    }
  }
  if (!fatal && a.plot) {
    if (sweep_export_plot(sw.database, a.plot, a.x, a.y, a.by, err, sizeof err)) {
      if (err[0]) cli_error("--plot: %s", err);
      rc = CLI_FAIL;
    } else {
      printf("plot        %s\n", a.plot);
    }
  }
  sweep_free(&sw);
  return rc;
}
