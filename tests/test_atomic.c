/* labels: unit -- atomic files (include/sprung/file.h): a commit replaces the file whole, an
 * abort leaves the old one, a failed commit leaves it too and no temporary behind; the file's
 * mode follows the umask (no umask() toggling anywhere: a thread that toggles it hands another
 * thread's new file mode 0666), also under threads writing at once. The table of temporaries in
 * flight: every open temporary is in it until commit or abort, spr_temp_remove_all removes them
 * (and a program's own scratch files) leaving the targets as they were, its limits, and a child
 * process killed by SIGTERM through a handler that calls it leaves no temporary. */
#define _GNU_SOURCE 1 // nftw's FTW_PHYS
#include "fixtures.h"

#include <dirent.h>
#include <ftw.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sprung/file.h"

static char g_dir[256];

static int setup(void** state) {
  snprintf(g_dir, sizeof g_dir, "%s/test_atomic_XXXXXX", SPRUNG_BINARY_DIR);
  return mkdtemp(g_dir) ? 0 : -1;
}

static int rm_one(const char* p, const struct stat* st, int flag, struct FTW* ftw) { return remove(p); }

static int teardown(void** state) { return nftw(g_dir, rm_one, 16, FTW_DEPTH | FTW_PHYS); }

static void put_file(const char* path, const char* text) {
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static void expect_text(const char* path, const char* text) {
  char buf[256] = "";
  FILE* f = fopen(path, "r");
  assert_non_null(f);
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  fclose(f);
  assert_string_equal(buf, text);
}

// the entries of a folder (no temporaries left behind)
static int entries_of(const char* dir) {
  DIR* d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  for (struct dirent* e; (e = readdir(d));) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  closedir(d);
  return n;
}
static int entries(void) { return entries_of(g_dir); }

// a fresh folder of the test's own in g_dir (the umask test leaves its files in g_dir)
static const char* subdir(const char* name) {
  static char d[300]; // g_dir (256) and a short name: room for a file name in a 512-byte path
  snprintf(d, sizeof d, "%s/%s", g_dir, name);
  assert_int_equal(mkdir(d, 0755), 0);
  return d;
}

static void test_commit_replaces(void** state) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/out.txt", g_dir);
  put_file(path, "old");
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  fputs("new text", spr_atomic_stream(a));
  fflush(spr_atomic_stream(a));
  expect_text(path, "old"); // nothing shows before the commit
  assert_int_equal(entries(), 2);
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  expect_text(path, "new text");
  assert_int_equal(entries(), 1);
  remove(path);
}

static void test_abort_leaves_the_old_file(void** state) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/keep.txt", g_dir);
  put_file(path, "old");
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  fputs("half a fi", spr_atomic_stream(a));
  spr_atomic_abort(a);
  expect_text(path, "old");
  assert_int_equal(entries(), 1);
  spr_atomic_abort(NULL);
  assert_int_equal(spr_atomic_commit(NULL, err, sizeof err), SPR_ERR_INVALID);
  remove(path);
}

static void test_failures_say_why(void** state) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/no/such/dir/x.txt", g_dir);
  assert_null(spr_atomic_open(path, err, sizeof err));
  assert_non_null(strstr(err, "cannot write '"));
  assert_non_null(strstr(err, "x.txt'"));
  // the target is a folder: the rename fails, the folder and the rest stay as they were
  snprintf(path, sizeof path, "%s/folder", g_dir);
  assert_int_equal(mkdir(path, 0755), 0);
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  fputs("text", spr_atomic_stream(a));
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_ERR_IO);
  assert_non_null(strstr(err, "cannot write '"));
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  assert_true(S_ISDIR(st.st_mode));
  assert_int_equal(entries(), 1);
  assert_int_equal(rmdir(path), 0);
}

// two writers of one file at once get two temporaries; the last commit wins
static void test_unique_temporaries(void** state) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/twice.txt", g_dir);
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  sprAtomicFile* b = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  assert_string_not_equal(spr_atomic_temp_path(a), spr_atomic_temp_path(b));
  assert_int_equal(strncmp(spr_atomic_temp_path(a), path, strlen(path)), 0); // beside the target
  fputs("a", spr_atomic_stream(a));
  fputs("b", spr_atomic_stream(b));
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  assert_int_equal(spr_atomic_commit(b, err, sizeof err), SPR_OK);
  expect_text(path, "b");
  assert_int_equal(entries(), 1);
  remove(path);
}

static mode_t mode_of(const char* path) {
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  return st.st_mode & 0777;
}

typedef struct {
  int id, bad;
} Job;

static void* writer(void* arg) {
  Job* j = arg;
  for (int i = 0; i < 40 && !j->bad; i++) {
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/t%d_%d.txt", g_dir, j->id, i);
    sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
    if (!a) {
      j->bad = 1;
      break;
    }
    fprintf(spr_atomic_stream(a), "%d %d\n", j->id, i);
    struct stat st;
    if (spr_atomic_commit(a, err, sizeof err) != SPR_OK || stat(path, &st) || (st.st_mode & 0777) != 0640) j->bad = 1;
  }
  return NULL;
}

static void test_mode_follows_the_umask(void** state) {
  mode_t old = umask(027); // the test's own umask; the library never reads or sets it
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/mode.txt", g_dir);
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  assert_int_equal(mode_of(spr_atomic_temp_path(a)), 0640);
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  assert_int_equal(mode_of(path), 0640);
  umask(022);
  a = spr_atomic_open(path, err, sizeof err);
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  assert_int_equal(mode_of(path), 0644);
  // four threads writing at once: every file gets the umask's mode
  umask(027);
  pthread_t th[4];
  Job jobs[4];
  for (int k = 0; k < 4; k++) {
    jobs[k] = (Job){k, 0};
    assert_int_equal(pthread_create(&th[k], NULL, writer, &jobs[k]), 0);
  }
  for (int k = 0; k < 4; k++) {
    pthread_join(th[k], NULL);
    assert_int_equal(jobs[k].bad, 0);
  }
  assert_int_equal(umask(old), 027); // nobody changed it meanwhile
}

// no source of the library, the models or the CLI calls umask()
static int g_umask_hits;
static int scan(const char* p, const struct stat* st, int flag, struct FTW* ftw) {
  size_t n = strlen(p);
  if (flag != FTW_F || n < 2 || p[n - 2] != '.' || (p[n - 1] != 'c' && p[n - 1] != 'h')) return 0;
  FILE* f = fopen(p, "r");
  if (!f) return 0;
  char line[4096];
  for (int k = 1; fgets(line, sizeof line, f); k++)
    if (strstr(line, "umask")) {
      print_error("%s:%d: %s", p, k, line);
      g_umask_hits++;
    }
  fclose(f);
  return 0;
}

static void test_no_umask_in_the_sources(void** state) {
  static const char* const dirs[] = {"engine", "contact", "actuators", "analysis", "robots", "cli", "studies", "json"};
  for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
    char d[512];
    snprintf(d, sizeof d, "%s/%s", SPRUNG_SOURCE_DIR, dirs[i]);
    assert_int_equal(nftw(d, scan, 16, FTW_PHYS), 0);
  }
  assert_int_equal(g_umask_hits, 0);
}

static int exists(const char* path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static void test_temp_table_follows_open_files(void** state) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/reg.txt", subdir("reg"));
  assert_int_equal(spr_temp_count(), 0);
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  sprAtomicFile* b = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  assert_int_equal(spr_temp_count(), 2);
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  assert_int_equal(spr_temp_count(), 1);
  spr_atomic_abort(b);
  assert_int_equal(spr_temp_count(), 0);
  assert_null(spr_atomic_open("", err, sizeof err)); // a failed open registers nothing
  assert_int_equal(spr_temp_count(), 0);
  remove(path);
}

// what a signal handler does: every temporary and registered scratch file goes, targets stay
static void test_remove_all_leaves_the_targets(void** state) {
  char path[512], scratch[512], err[512];
  const char* dir = subdir("remove_all");
  snprintf(path, sizeof path, "%s/target.txt", dir);
  snprintf(scratch, sizeof scratch, "%s/scratch.csv", dir);
  put_file(path, "old");
  put_file(scratch, "scratch");
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  fputs("half written", spr_atomic_stream(a));
  fflush(spr_atomic_stream(a));
  char tmp[600];
  snprintf(tmp, sizeof tmp, "%s", spr_atomic_temp_path(a));
  const int slot = spr_temp_register(scratch);
  assert_true(slot >= 0);
  assert_int_equal(entries_of(dir), 3);
  assert_int_equal(spr_temp_remove_all(), 2);
  assert_false(exists(tmp));
  assert_false(exists(scratch));
  expect_text(path, "old");
  assert_int_equal(entries_of(dir), 1);
  assert_int_equal(spr_temp_remove_all(), 0); // nothing left to remove
  // a commit after it fails (its temporary is gone) and the target still stays
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_ERR_IO);
  assert_non_null(strstr(err, "target.txt'"));
  expect_text(path, "old");
  assert_int_equal(spr_temp_count(), 1); // the scratch file until it is unregistered
  spr_temp_unregister(slot);
  assert_int_equal(spr_temp_count(), 0);
  remove(path);
}

static void test_temp_table_limits(void** state) {
  char err[512], path[512];
  assert_int_equal(spr_temp_register(NULL), -1);
  assert_int_equal(spr_temp_register(""), -1);
  char* long_path = malloc(SPR_TEMP_PATH_MAX + 1);
  assert_non_null(long_path);
  memset(long_path, 'a', SPR_TEMP_PATH_MAX);
  long_path[SPR_TEMP_PATH_MAX] = 0;
  assert_int_equal(spr_temp_register(long_path), -1); // SPR_TEMP_PATH_MAX bytes without its zero
  long_path[SPR_TEMP_PATH_MAX - 1] = 0;
  int slot = spr_temp_register(long_path); // the longest it holds
  assert_true(slot >= 0);
  spr_temp_unregister(slot);
  free(long_path);
  spr_temp_unregister(-1); // ignored
  spr_temp_unregister(SPR_TEMP_MAX);
  assert_int_equal(spr_temp_count(), 0);
  // a full table: the next registration fails, distinct slots before it
  int slots[SPR_TEMP_MAX];
  for (int i = 0; i < SPR_TEMP_MAX; i++) {
    snprintf(path, sizeof path, "%s/none%d", g_dir, i);
    slots[i] = spr_temp_register(path);
    assert_true(slots[i] >= 0 && slots[i] < SPR_TEMP_MAX);
    for (int k = 0; k < i; k++) assert_int_not_equal(slots[k], slots[i]);
  }
  assert_int_equal(spr_temp_count(), SPR_TEMP_MAX);
  assert_int_equal(spr_temp_register("one too many"), -1);
  // the atomic writer still works when the table is full, its file only not registered
  snprintf(path, sizeof path, "%s/full.txt", g_dir);
  sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
  assert_non_null(a);
  fputs("written", spr_atomic_stream(a));
  assert_int_equal(spr_atomic_commit(a, err, sizeof err), SPR_OK);
  expect_text(path, "written");
  assert_int_equal(spr_temp_count(), SPR_TEMP_MAX);
  assert_int_equal(spr_temp_remove_all(), 0); // the none* files do not exist
  for (int i = 0; i < SPR_TEMP_MAX; i++) spr_temp_unregister(slots[i]);
  assert_int_equal(spr_temp_count(), 0);
  remove(path);
}

// the CLI's way (cli/main.c) in a child process: SIGTERM while a file is half written
static void on_term(int sig) {
  spr_temp_remove_all();
  signal(sig, SIG_DFL);
  raise(sig);
}

static void test_signal_leaves_no_temporary(void** state) {
  char path[512], err[512];
  const char* dir = subdir("signal");
  snprintf(path, sizeof path, "%s/signal.txt", dir);
  put_file(path, "old");
  int fds[2];
  assert_int_equal(pipe(fds), 0);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    signal(SIGTERM, on_term);
    sprAtomicFile* a = spr_atomic_open(path, err, sizeof err);
    if (!a) _exit(3);
    for (int i = 0; i < 100000; i++) fputs("0123456789", spr_atomic_stream(a)); // 1 MB
    fflush(spr_atomic_stream(a));
    if (write(fds[1], "r", 1) != 1) _exit(4);
    for (;;) pause(); // until the signal
  }
  char c = 0;
  close(fds[1]);
  const ssize_t got = read(fds[0], &c, 1);
  close(fds[0]);
  const int before = entries_of(dir); // the target and the child's temporary
  kill(pid, SIGTERM);                 // before any assertion: no child outlives a failure
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_int_equal(got, 1);
  assert_int_equal(before, 2);
  assert_true(WIFSIGNALED(status));
  assert_int_equal(WTERMSIG(status), SIGTERM);
  assert_int_equal(entries_of(dir), 1);
  expect_text(path, "old");
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_commit_replaces),
      cmocka_unit_test(test_abort_leaves_the_old_file),
      cmocka_unit_test(test_failures_say_why),
      cmocka_unit_test(test_unique_temporaries),
      cmocka_unit_test(test_mode_follows_the_umask),
      cmocka_unit_test(test_no_umask_in_the_sources),
      cmocka_unit_test(test_temp_table_follows_open_files),
      cmocka_unit_test(test_remove_all_leaves_the_targets),
      cmocka_unit_test(test_temp_table_limits),
      cmocka_unit_test(test_signal_leaves_no_temporary),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
