/* labels: unit -- atomic files (include/sprung/file.h): a commit replaces the file whole, an
 * abort leaves the old one, a failed commit leaves it too and no temporary behind; the file's
 * mode follows the umask (no umask() toggling anywhere: a thread that toggles it hands another
 * thread's new file mode 0666), also under threads writing at once. */
#define _GNU_SOURCE 1 // nftw's FTW_PHYS
#include "fixtures.h"

#include <dirent.h>
#include <ftw.h>
#include <pthread.h>
#include <stdlib.h>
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

// the folder's entries (no temporaries left behind)
static int entries(void) {
  DIR* d = opendir(g_dir);
  assert_non_null(d);
  int n = 0;
  for (struct dirent* e; (e = readdir(d));) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  closedir(d);
  return n;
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_commit_replaces),        cmocka_unit_test(test_abort_leaves_the_old_file),
      cmocka_unit_test(test_failures_say_why),       cmocka_unit_test(test_unique_temporaries),
      cmocka_unit_test(test_mode_follows_the_umask), cmocka_unit_test(test_no_umask_in_the_sources),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
