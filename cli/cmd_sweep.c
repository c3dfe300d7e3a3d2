/* sprung — cli/cmd_sweep.c: `sprung sweep SPEC`: a parameter sweep over any command with --json
 * output, on a thread pool (--jobs) or, under mpirun, on Open MPI ranks (cli/sweep_mpi.c). */
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sweep.h"

void help_sweep(FILE* out) {
  fputs("usage: sprung sweep SPEC.json [--jobs N] [--db FILE] [--retry-failed] [--list]\n"
        "\n"
        "Run one command over a set of parameter values and record every run in SQLite. SPEC is\n"
        "a JSON object:\n"
        "  {\"command\": \"drop\",                       any sprung command with --json output\n"
        "   \"args\": [\"--variant\", \"bsea\"],           fixed arguments\n"
        "   \"parameters\": {\"height\": [0.05, 0.1],    options to vary: a list of values,\n"
        "                  \"stiffness-scale\": {\"linspace\": [1, 20, 4]},   or linspace/logspace\n"
        "                  \"k\": {\"range\": [10, 90]}},  (range/log_range: Latin hypercube)\n"
        "   \"design\": \"grid\",                          or {\"latin_hypercube\": {\"samples\": N, \"seed\": S}}\n"
        "   \"metrics\": [\"peak_grf\", \"bounces.0.energy_restitution\"],  keys of the command's JSON\n"
        "   \"database\": \"sweep.db\"}                    relative to SPEC (default SPEC's name .db)\n"
        "Every point runs `sprung COMMAND ARGS --NAME VALUE ... --json` as its own process, so a row\n"
        "holds exactly what the single command prints (column json) and a failing point records its\n"
        "error while the sweep goes on. Table `runs`: point, key, p_<parameter>..., m_<metric>...,\n"
        "status (ok|failed), error, exit_code, wall_s, version, model_hash, json, finished. Rows are\n"
        "committed one by one: rerunning a sweep skips the points already recorded.\n"
        "\n"
        "  --jobs N         simultaneous runs (default: every core)\n"
        "  --db FILE        the database (overrides the spec's)\n"
        "  --retry-failed   run again the points recorded as failed\n"
        "  --list           print the points' command lines and exit\n"
        "Under Open MPI (`mpirun -n N sprung sweep SPEC`) rank 0 hands out points and writes the\n"
        "database, the other ranks run them; only rank 0 needs the database's folder, the spec is\n"
        "sent to every rank. The exit code is 0 when every point is recorded and none failed, 1 when\n"
        "some failed (their errors are in the table), 2 for a bad spec or option.\n",
        out);
}

typedef struct {
  const Sweep* sw;
  SweepDb* db;
  const char* exe;
  int* todo;
  int ntodo, next;
  int fatal;
  char fatal_msg[1024];
  SweepProgress progress;
  pthread_mutex_t lock;
} Pool;

static void* worker(void* arg) {
  Pool* p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    int k = p->fatal || p->next >= p->ntodo ? -1 : p->next++;
    pthread_mutex_unlock(&p->lock);
    if (k < 0) return NULL;
    SweepResult r;
    sweep_run_point(p->sw, p->todo[k], p->exe, &r);
    pthread_mutex_lock(&p->lock);
    char err[1024];
    int rc = p->fatal ? 0 : sweep_db_record(p->db, p->sw, p->todo[k], &r, err, sizeof err);
    if (rc) {
      p->fatal = 1;
      snprintf(p->fatal_msg, sizeof p->fatal_msg, "%s", err);
    } else {
      sweep_progress_update(&p->progress, r.ok);
    }
    pthread_mutex_unlock(&p->lock);
    sweep_result_free(&r);
  }
}

// Under mpirun, hand over to the MPI driver beside this executable (the plain CLI does not
// link Open MPI, so single runs stay light).
static int under_mpi(void) {
  const char* n = getenv("OMPI_COMM_WORLD_SIZE");
  if (!n) n = getenv("PMI_SIZE");
  return n && atoi(n) > 1;
}

int cmd_sweep(int argc, char** argv) {
  const char* spec = NULL;
  const char* dbpath = NULL;
  long jobs = sysconf(_SC_NPROCESSORS_ONLN);
  int retry = 0, list = 0;
  for (int i = 1; i < argc; i++) {
    const char* o = argv[i];
    const char* v;
    if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
      help_sweep(stdout);
      return CLI_OK;
    } else if (!strcmp(o, "--jobs")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      char* end;
      errno = 0;
      jobs = strtol(v, &end, 10);
      if (errno || *end || jobs < 1 || jobs > 1024) {
        cli_error("--jobs: '%s' is not a whole number from 1 to 1024", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--db")) {
      if (!(dbpath = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else if (!strcmp(o, "--retry-failed")) {
      retry = 1;
    } else if (!strcmp(o, "--list")) {
      list = 1;
    } else if (o[0] == '-') {
      cli_error("sweep: unknown option '%s' (see sprung sweep --help)", o);
      return CLI_USAGE;
    } else if (spec) {
      cli_error("sweep: one SPEC only ('%s' and '%s')", spec, o);
      return CLI_USAGE;
    } else {
      spec = o;
    }
  }
  if (!spec) {
    cli_error("sweep: no SPEC given (see sprung sweep --help)");
    return CLI_USAGE;
  }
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
    cli_error("sweep: running under MPI, but the MPI driver '%s' cannot be started (%s): build sprung with "
              "Open MPI (Debian libopenmpi-dev)", drv, strerror(errno));
    return CLI_FAIL;
  }
  Sweep sw;
  char err[2048];
  if (sweep_load(&sw, spec, exe, err, sizeof err)) {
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
  SweepDb* db = sweep_db_open(&sw, err, sizeof err);
  if (!db) {
    cli_error("%s", err);
    sweep_free(&sw);
    return CLI_FAIL;
  }
  Pool p;
  memset(&p, 0, sizeof p);
  p.sw = &sw;
  p.db = db;
  p.exe = exe;
  p.todo = malloc(sizeof(int) * (size_t)(sw.npoint ? sw.npoint : 1));
  if (!p.todo) {
    cli_error("sweep: out of memory");
    sweep_db_close(db);
    sweep_free(&sw);
    return CLI_FAIL;
  }
  if (retry) sweep_db_forget_failed(db);
  for (int i = 0; i < sw.npoint; i++) {
    int done = sweep_db_done(db, &sw, i);
    if (done < 0) {
      cli_error("sweep: cannot read the database '%s'", sw.database);
      free(p.todo);
      sweep_db_close(db);
      sweep_free(&sw);
      return CLI_FAIL;
    }
    if (!done) p.todo[p.ntodo++] = i;
  }
  pthread_mutex_init(&p.lock, NULL);
  sweep_progress_start(&p.progress, sw.npoint, sw.npoint - p.ntodo);
  int nthreads = (int)(jobs < p.ntodo ? jobs : p.ntodo);
  pthread_t th[1024];
  int started = 0;
  for (int t = 0; t < nthreads; t++)
    if (pthread_create(&th[t], NULL, worker, &p) == 0) started++;
  if (nthreads > 0 && started == 0) worker(&p);
  for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
  sweep_progress_end(&p.progress);
  pthread_mutex_destroy(&p.lock);
  int rc = CLI_OK;
  if (p.fatal) {
    cli_error("%s", p.fatal_msg);
    rc = CLI_USAGE;
  } else {
    int failed = sweep_db_count_failed(db);
    printf("sweep %s: %d points, %d run now, %d already recorded, %d failed in all; results in %s (table runs)\n", spec,
           sw.npoint, p.progress.done, sw.npoint - p.ntodo, failed, sw.database);
    if (failed > 0) rc = CLI_FAIL;
  }
  free(p.todo);
  sweep_db_close(db);
  sweep_free(&sw);
  return rc;
}
