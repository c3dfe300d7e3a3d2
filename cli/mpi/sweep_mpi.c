/* sprung — cli/sweep_mpi.c: `mpirun -n N sprung sweep SPEC` (the CLI hands over to this driver,
 * sprung-sweep-mpi, when it sees it was started by mpirun). Rank 0 reads the spec and sends it
 * to every rank (no shared filesystem needed), hands out point indices on request, writes the
 * database and also runs points in a thread of its own; the other ranks run points and send
 * their results back. Only rank 0's thread calls MPI (MPI_THREAD_FUNNELED). */
#include <limits.h>
#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../sweep.h"

enum { TAG_REQUEST = 1, TAG_POINT = 2, TAG_RESULT = 3 };

typedef struct {
  Sweep sw;
  SweepDb* db;
  const char* exe;
  int* pending;
  int npending, next, local_done, fatal, stale;
  char fatal_msg[1024];
  SweepProgress progress;
  pthread_mutex_t lock;
} Master;

static int take(Master* m) {
  pthread_mutex_lock(&m->lock);
  int k = m->fatal || m->next >= m->npending ? -1 : m->pending[m->next++];
  pthread_mutex_unlock(&m->lock);
  return k;
}

static void record(Master* m, int point, SweepResult* r) {
  char err[1024];
  pthread_mutex_lock(&m->lock);
  if (!m->fatal) {
    int rc = sweep_db_record(m->db, &m->sw, point, r, err, sizeof err);
    if (rc) {
      m->fatal = 1;
      snprintf(m->fatal_msg, sizeof m->fatal_msg, "%s", err);
    } else {
      sweep_progress_update(&m->progress, r->ok);
    }
  }
  pthread_mutex_unlock(&m->lock);
}

static void* local_worker(void* arg) {
  Master* m = arg;
  for (int k; (k = take(m)) >= 0;) {
    SweepResult r;
    sweep_run_point(&m->sw, k, m->exe, &r);
    record(m, k, &r);
    sweep_result_free(&r);
  }
  pthread_mutex_lock(&m->lock);
  m->local_done = 1;
  pthread_mutex_unlock(&m->lock);
  return NULL;
}

// a result travels as "point ok exit_code wall timed_out\nerror\njson"
static char* pack(int point, const SweepResult* r, int* len) {
  size_t n = strlen(r->error) + (r->json ? strlen(r->json) : 0) + 96;
  char* b = malloc(n);
  if (!b) return NULL;
  *len = snprintf(b, n, "%d %d %d %.17g %d\n%s\n%s", point, r->ok, r->exit_code, r->wall_s, r->timed_out, r->error,
                  r->json ? r->json : "") +
         1;
  return b;
}

static int unpack(char* b, SweepResult* r) {
  memset(r, 0, sizeof *r);
  int point = -1, n = 0;
  if (sscanf(b, "%d %d %d %lf %d%n", &point, &r->ok, &r->exit_code, &r->wall_s, &r->timed_out, &n) != 5) return -1;
  char* e = strchr(b + n, '\n');
  if (!e) return -1;
  char* j = strchr(e + 1, '\n');
  if (!j) return -1;
  snprintf(r->error, sizeof r->error, "%.*s", (int)(j - e - 1), e + 1);
  if (r->ok) {
    size_t jl = strlen(j + 1);
    r->json = malloc(jl + 1);
    if (!r->json) return -1;
    memcpy(r->json, j + 1, jl + 1);
  }
  return point;
}

static int usage_error(const char* msg) {
  fprintf(stderr, "sprung: error: %s\n", msg);
  return 2;
}

int main(int argc, char** argv) {
  int provided, rank, size;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // the same options as `sprung sweep` (argv[1] is "sweep" when started by the CLI)
  const char* spec = NULL;
  const char* dbpath = NULL;
  int retry = 0, retry_timeout = 0, allow_plugins = 0, bad = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "sweep") && i == 1) continue;
    if (!strcmp(argv[i], "--db") && i + 1 < argc)
      dbpath = argv[++i];
    else if (!strcmp(argv[i], "--jobs") && i + 1 < argc)
      i++; // one run per rank under MPI
    else if (!strcmp(argv[i], "--retry-failed"))
      retry = 1;
    else if (!strcmp(argv[i], "--retry-timeout"))
      retry_timeout = 1;
    else if (!strcmp(argv[i], "--allow-plugins"))
      allow_plugins = 1;
    else if (argv[i][0] == '-')
      bad = 1;
    else
      spec = argv[i];
  }
  char exe[PATH_MAX];
  const char* env = getenv("SPRUNG_EXE");
  if (env)
    snprintf(exe, sizeof exe, "%s", env);
  else { // beside this driver
    sweep_self_exe(exe, sizeof exe);
    char* slash = strrchr(exe, '/');
    if (slash) snprintf(slash + 1, sizeof exe - (size_t)(slash + 1 - exe), "sprung");
  }
  // rank 0 reads the spec and sends it to everyone
  long len = 0;
  char* text = NULL;
  char err[2048] = "";
  if (rank == 0) {
    FILE* f = spec && !bad ? fopen(spec, "rb") : NULL;
    if (f) {
      fseek(f, 0, SEEK_END);
      len = ftell(f);
      fseek(f, 0, SEEK_SET);
      text = malloc((size_t)len + 1);
      if (!text || fread(text, 1, (size_t)len, f) != (size_t)len)
        len = -1;
      else
        text[len] = 0;
      fclose(f);
    } else {
      len = -1;
    }
  }
  MPI_Bcast(&len, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  if (len < 0) {
    int rc = rank == 0
                 ? usage_error(bad ? "sweep: unknown option (see sprung sweep --help)" : "sweep: cannot read the SPEC")
                 : 2;
    MPI_Finalize();
    return rc;
  }
  if (rank != 0) text = malloc((size_t)len + 1);
  MPI_Bcast(text, (int)len + 1, MPI_CHAR, 0, MPI_COMM_WORLD);

  Master m;
  memset(&m, 0, sizeof m);
  // every rank parses the spec (the points must agree); only rank 0 checks the options
  int ok = sweep_parse(&m.sw, spec ? spec : "spec", text, exe, allow_plugins ? SWEEP_ALLOW_PLUGINS : 0, err,
                       sizeof err) == 0;
  free(text);
  int all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!all_ok) {
    if (rank == 0) fprintf(stderr, "sprung: error: %s\n", err);
    sweep_free(&m.sw);
    MPI_Finalize();
    return 2;
  }
  if (rank != 0) { // worker: ask, run, answer
    int point;
    MPI_Send(NULL, 0, MPI_CHAR, 0, TAG_REQUEST, MPI_COMM_WORLD);
    for (;;) {
      MPI_Recv(&point, 1, MPI_INT, 0, TAG_POINT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (point < 0) break;
      SweepResult r;
      sweep_run_point(&m.sw, point, exe, &r);
      int n = 0;
      char* b = pack(point, &r, &n);
      if (!b) { // cannot happen short of memory exhaustion: report the point as failed
        snprintf(r.error, sizeof r.error, "out of memory on rank %d", rank);
        sweep_result_free(&r);
        r.ok = 0;
        b = pack(point, &r, &n);
      }
      MPI_Send(b, n, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD);
      free(b);
      sweep_result_free(&r);
    }
    sweep_free(&m.sw);
    MPI_Finalize();
    return 0;
  }
  if (dbpath) snprintf(m.sw.database, sizeof m.sw.database, "%s", dbpath);
  m.exe = exe;
  // only rank 0 reads the files the points name (for their hashes) and writes the database,
  // which must not be one of them
  const char* clash = NULL;
  err[0] = 0;
  if (sweep_hash_inputs(&m.sw, err, sizeof err) == 0 && (clash = sweep_input_named(&m.sw, m.sw.database)))
    snprintf(err, sizeof err, "'%s' is an input of this run (%s): it would be overwritten; choose another database",
             m.sw.database, clash);
  for (int k = 0; k < m.sw.nargs && !clash && !err[0]; k++)
    if (!strcmp(m.sw.args[k], m.sw.database))
      snprintf(err, sizeof err, "the database '%s' is an argument of every point: choose another database",
               m.sw.database);
  const int refused = err[0] != 0; // a usage error (exit 2), as `sprung sweep` says it
  m.db = refused ? NULL : sweep_db_open(&m.sw, err, sizeof err);
  m.pending = malloc(sizeof(int) * (size_t)(m.sw.npoint ? m.sw.npoint : 1));
  int rc = 0;
  if (!m.db || !m.pending) {
    fprintf(stderr, "sprung: error: %s\n", m.db ? "out of memory" : err);
    rc = refused ? 2 : 1;
    m.fatal = 1;
  } else {
    if (retry) sweep_db_forget_failed(m.db);
    if (retry_timeout) sweep_db_forget_timeouts(m.db);
    for (int i = 0; i < m.sw.npoint; i++) {
      const int done = sweep_db_done(m.db, &m.sw, i);
      if (done == 0 || done == 2) m.pending[m.npending++] = i; // 2: a file it reads changed
      m.stale += done == 2;
    }
  }
  pthread_mutex_init(&m.lock, NULL);
  sweep_progress_start(&m.progress, m.sw.npoint, m.sw.npoint - m.npending);
  pthread_t th;
  int have_thread = pthread_create(&th, NULL, local_worker, &m) == 0;
  int active = size - 1;
  while (active > 0) {
    MPI_Status st;
    int flag = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      struct timespec ts = {0, 1000000};
      nanosleep(&ts, NULL);
      continue;
    }
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    char* b = malloc((size_t)n + 1);
    MPI_Recv(b, n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == TAG_RESULT && b) {
      b[n] = 0;
      SweepResult r;
      int point = unpack(b, &r);
      if (point >= 0) record(&m, point, &r);
      sweep_result_free(&r);
    }
    free(b);
    int next = take(&m);
    MPI_Send(&next, 1, MPI_INT, st.MPI_SOURCE, TAG_POINT, MPI_COMM_WORLD);
    if (next < 0) active--;
  }
  if (have_thread)
    pthread_join(th, NULL);
  else
    local_worker(&m);
  sweep_progress_end(&m.progress);
  if (m.fatal && m.db) {
    fprintf(stderr, "sprung: error: %s\n", m.fatal_msg);
    rc = 2;
  } else if (m.db) {
    int failed = sweep_db_count_failed(m.db), timeouts = sweep_db_count_timeouts(m.db);
    if (m.stale > 0) printf("sweep %s: %d recorded points read files that changed since: run again\n", spec, m.stale);
    printf(
        "sweep %s: %d points on %d ranks, %d run now, %d already recorded, %d failed in all; results in %s (table "
        "runs)\n",
        spec, m.sw.npoint, size, m.progress.done, m.sw.npoint - m.npending, failed, m.sw.database);
    if (timeouts > 0)
      printf("sweep %s: %d of the failed points timed out (limit %g s; --retry-timeout runs them again)\n", spec,
             timeouts, m.sw.timeout_s);
    if (failed > 0) rc = 1;
  }
  pthread_mutex_destroy(&m.lock);
  free(m.pending);
  sweep_db_close(m.db);
  sweep_free(&m.sw);
  MPI_Finalize();
  return rc;
}
