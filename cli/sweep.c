/* sprung — cli/sweep.c: the sweep engine (cli/sweep.h): the spec (libcjson), the points, one
 * child process per point, the SQLite results table, the progress line. */
#define _GNU_SOURCE // dl_iterate_phdr (link.h)
#include "sweep.h"
#include "json_out.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <link.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sprung/base.h"
#include "sprung/geom.h"
#include "sprung/urdf.h"

extern char** environ;

static void say(char* err, size_t n, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(char* err, size_t n, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, n, fmt, ap);
  va_end(ap);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sweep_self_exe(char* out, size_t n) {
  ssize_t k = readlink("/proc/self/exe", out, n - 1);
  if (k <= 0) return -1;
  out[k] = 0;
  return 0;
}

// ---------------------------------------------------------------- child processes

// The children running now, by process group (each child leads its own, so a point that
// starts processes of its own is killed whole): a signal that ends the sweep ends them too.
#define MAX_CHILDREN 1100
static volatile pid_t g_child[MAX_CHILDREN];
static pthread_mutex_t g_child_lock = PTHREAD_MUTEX_INITIALIZER;
static struct sigaction g_old_action[4];
static const int kForwarded[4] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

static void on_fatal_signal(int sig) {
  for (int k = 0; k < MAX_CHILDREN; k++) {
    pid_t p = g_child[k];
    if (p > 0) kill(-p, SIGKILL);
  }
  for (int k = 0; k < 4; k++)
    if (kForwarded[k] == sig) {
      // then what was there before: another handler, or the default (the sweep ends)
      if (g_old_action[k].sa_handler != SIG_DFL && g_old_action[k].sa_handler != SIG_IGN &&
          !(g_old_action[k].sa_flags & SA_SIGINFO)) {
        g_old_action[k].sa_handler(sig);
        return;
      }
      sigaction(sig, &g_old_action[k], NULL);
      raise(sig);
    }
}

static void install_forwarding(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_fatal_signal;
  sigemptyset(&sa.sa_mask);
  for (int k = 0; k < 4; k++) {
    sigaction(kForwarded[k], NULL, &g_old_action[k]);
    if (g_old_action[k].sa_handler == SIG_IGN) continue; // nohup: stay immune
    sigaction(kForwarded[k], &sa, NULL);
  }
}

static int child_register(pid_t pid) {
  static pthread_once_t once = PTHREAD_ONCE_INIT;
  pthread_once(&once, install_forwarding);
  pthread_mutex_lock(&g_child_lock);
  int slot = -1;
  for (int k = 0; k < MAX_CHILDREN && slot < 0; k++)
    if (g_child[k] == 0) g_child[slot = k] = pid;
  pthread_mutex_unlock(&g_child_lock);
  return slot;
}

static void child_unregister(int slot) {
  if (slot < 0) return;
  pthread_mutex_lock(&g_child_lock);
  g_child[slot] = 0;
  pthread_mutex_unlock(&g_child_lock);
}

// Run argv, collecting stdout and stderr (both read as they come, so neither pipe fills). With
// timeout > 0 (s), a child still running then is killed with its process group (*timed_out).
static int run_child(char* const* argv, double timeout, char** out, char** errtext, int* code, double* wall,
                     int* timed_out) {
  int po[2], pe[2];
  *out = *errtext = NULL;
  *code = -1;
  *timed_out = 0;
  if (pipe2(po, O_CLOEXEC)) return -1;
  if (pipe2(pe, O_CLOEXEC)) {
    close(po[0]), close(po[1]);
    return -1;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, po[1], 1);
  posix_spawn_file_actions_adddup2(&fa, pe[1], 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  posix_spawnattr_setpgroup(&at, 0); // its own process group, killed whole
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP);
  pid_t pid;
  double t0 = now_s();
  int rc = posix_spawn(&pid, argv[0], &fa, &at, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  close(po[1]);
  close(pe[1]);
  if (rc) {
    close(po[0]), close(pe[0]);
    errno = rc;
    return -1;
  }
  int slot = child_register(pid);
  size_t cap[2] = {4096, 1024}, len[2] = {0, 0};
  char* buf[2] = {malloc(cap[0]), malloc(cap[1])};
  struct pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
  int open_fds = 2;
  double killed_at = 0;
  while (open_fds > 0 && buf[0] && buf[1]) {
    int wait_ms = -1;
    const double t = now_s();
    if (killed_at > 0) { // the group is dead; a process that left it may hold the pipes: 2 s more
      if (t - killed_at > 2) break;
      wait_ms = 100;
    } else if (timeout > 0) {
      if (t - t0 >= timeout) {
        kill(-pid, SIGKILL);
        *timed_out = 1;
        killed_at = t;
        continue;
      }
      const double left = (timeout - (t - t0)) * 1e3 + 1;
      wait_ms = left > 60000 ? 60000 : (int)left;
    }
    int pr = poll(fds, 2, wait_ms);
    if (pr < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2 && pr > 0; k++) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      if (len[k] + 4096 + 1 > cap[k]) {
        char* nb = realloc(buf[k], cap[k] * 2 + 4096);
        if (!nb) break;
        buf[k] = nb;
        cap[k] = cap[k] * 2 + 4096;
      }
      ssize_t r = read(fds[k].fd, buf[k] + len[k], 4096);
      if (r > 0)
        len[k] += (size_t)r;
      else if (r == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        open_fds--;
      }
    }
  }
  for (int k = 0; k < 2; k++)
    if (fds[k].fd >= 0) close(fds[k].fd);
  if (!buf[0] || !buf[1]) kill(-pid, SIGKILL); // out of memory: do not wait for it forever
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  child_unregister(slot);
  *wall = now_s() - t0;
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  for (int k = 0; k < 2; k++)
    if (buf[k]) buf[k][len[k]] = 0;
  *out = buf[0];
  *errtext = buf[1];
  return (buf[0] && buf[1]) ? 0 : -1;
}

// ---------------------------------------------------------------- the spec

static char* read_file(const char* path, char* err, size_t errsz) {
  FILE* f = fopen(path, "rb");
  if (!f) {
    say(err, errsz, "cannot read '%s': %s", path, strerror(errno));
    return NULL;
  }
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    say(err, errsz, "'%s' is a directory, not a sweep spec", path);
    return NULL;
  }
  size_t cap = 4096, n = 0;
  char* s = malloc(cap);
  for (size_t r; s && (r = fread(s + n, 1, cap - n - 1, f)) > 0;) {
    n += r;
    if (n + 1 == cap) {
      if (cap > (64u << 20)) {
        free(s);
        s = NULL;
        say(err, errsz, "'%s': larger than 64 MiB, not a sweep spec", path);
        break;
      }
      char* ns = realloc(s, cap *= 2);
      if (!ns) free(s);
      s = ns;
    }
  }
  fclose(f);
  if (s)
    s[n] = 0;
  else if (!*err)
    say(err, errsz, "out of memory reading '%s'", path);
  return s;
}

static char* dup_str(const char* s) {
  size_t n = strlen(s) + 1;
  char* d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static void number_text(double v, char* out, size_t n) {
  // the shortest text that reads back as the same double
  for (int p = 1; p <= 17; p++) {
    snprintf(out, n, "%.*g", p, v);
    if (strtod(out, NULL) == v) return;
  }
}

static void column_name(const char* prefix, const char* name, char* out, size_t n) {
  size_t k = (size_t)snprintf(out, n, "%s", prefix);
  for (const char* c = name; *c && k + 1 < n; c++)
    out[k++] = (char)((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ? *c : '_');
  out[k] = 0;
}

static int check_keys(const cJSON* obj, const char* where, const char* const* allowed, char* err, size_t errsz) {
  for (const cJSON* it = obj->child; it; it = it->next) {
    int ok = 0;
    for (int i = 0; allowed[i]; i++) ok |= !strcmp(it->string, allowed[i]);
    if (!ok) {
      char list[256] = "";
      for (int i = 0; allowed[i]; i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, allowed[i], sizeof list - strlen(list) - 1);
      }
      say(err, errsz, "%s: unknown key '%s' (known: %s)", where, it->string, list);
      return -1;
    }
  }
  return 0;
}

// values of one grid parameter: a list, or {"linspace": [lo, hi, n]}, {"logspace": [a, b, n]}
// (10^a .. 10^b), {"range": [lo, hi]} / {"log_range": [lo, hi]} (Latin hypercube only)
static int parse_param(SweepParam* p, const cJSON* v, const char* where, char* err, size_t errsz) {
  char txt[64];
  if (cJSON_IsArray(v)) {
    int n = cJSON_GetArraySize(v);
    if (n == 0) {
      say(err, errsz, "%s: the list of values is empty", where);
      return -1;
    }
    p->values = calloc((size_t)n, sizeof(char*));
    if (!p->values) return say(err, errsz, "out of memory"), -1;
    for (const cJSON* e = v->child; e; e = e->next) {
      if (cJSON_IsNumber(e)) {
        if (!isfinite(e->valuedouble)) return say(err, errsz, "%s: a value is not finite", where), -1;
        number_text(e->valuedouble, txt, sizeof txt);
      } else if (cJSON_IsString(e) && e->valuestring[0] && strlen(e->valuestring) < sizeof txt) {
        snprintf(txt, sizeof txt, "%s", e->valuestring);
      } else {
        say(err, errsz, "%s: values must be numbers or non-empty strings (under 64 characters)", where);
        return -1;
      }
      for (int k = 0; k < p->nvalues; k++) // a point is known by its values: each once
        if (!strcmp(p->values[k], txt)) return say(err, errsz, "%s: the value '%s' is listed twice", where, txt), -1;
      if (!(p->values[p->nvalues++] = dup_str(txt))) return say(err, errsz, "out of memory"), -1;
    }
    return 0;
  }
  if (!cJSON_IsObject(v) || !v->child || v->child->next) {
    say(err, errsz,
        "%s: give a list of values or one of {\"linspace\": [lo, hi, n]}, {\"logspace\": [a, b, n]}, "
        "{\"range\": [lo, hi]}, {\"log_range\": [lo, hi]}",
        where);
    return -1;
  }
  const cJSON* a = v->child;
  const char* kind = a->string;
  int is_space = !strcmp(kind, "linspace") || !strcmp(kind, "logspace");
  int is_range = !strcmp(kind, "range") || !strcmp(kind, "log_range");
  if (!is_space && !is_range) {
    say(err, errsz, "%s: unknown range kind '%s' (linspace, logspace, range, log_range)", where, kind);
    return -1;
  }
  int want = is_space ? 3 : 2;
  double x[3] = {0, 0, 0};
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != want) {
    say(err, errsz, "%s.%s: needs %d numbers", where, kind, want);
    return -1;
  }
  int k = 0;
  for (const cJSON* e = a->child; e; e = e->next, k++) {
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
      return say(err, errsz, "%s.%s: needs %d numbers", where, kind, want), -1;
    x[k] = e->valuedouble;
  }
  if (is_range) {
    if (!(x[1] > x[0]))
      return say(err, errsz, "%s.%s: empty range [%g, %g] (needs lo < hi)", where, kind, x[0], x[1]), -1;
    if (!strcmp(kind, "log_range") && !(x[0] > 0)) return say(err, errsz, "%s.log_range: needs 0 < lo < hi", where), -1;
    p->lhs = 1;
    p->lhs_log = !strcmp(kind, "log_range");
    p->lo = x[0];
    p->hi = x[1];
    return 0;
  }
  if (x[2] != floor(x[2]) || x[2] < 1 || x[2] > 100000)
    return say(err, errsz, "%s.%s: the count must be an integer from 1 to 100000 (got %g)", where, kind, x[2]), -1;
  int n = (int)x[2];
  if (n > 1 && x[1] == x[0]) return say(err, errsz, "%s.%s: empty range (lo = hi with %d points)", where, kind, n), -1;
  p->values = calloc((size_t)n, sizeof(char*));
  if (!p->values) return say(err, errsz, "out of memory"), -1;
  for (int i = 0; i < n; i++) {
    double t = n == 1 ? 0 : (double)i / (n - 1);
    double val = x[0] + t * (x[1] - x[0]);
    if (!strcmp(kind, "logspace")) val = pow(10.0, val);
    number_text(val, txt, sizeof txt);
    // the values rise (or fall) monotonically, so two that round to one double are neighbours;
    // a point is known by its values, so a repeat is refused rather than run twice
    if (p->nvalues > 0 && !strcmp(p->values[p->nvalues - 1], txt))
      return say(err, errsz,
                 "%s.%s: values %d and %d of %d are both %s (the range [%.17g, %.17g] is too narrow for %d distinct "
                 "doubles): use fewer points or a wider range",
                 where, kind, p->nvalues, p->nvalues + 1, n, txt, x[0], x[1], n),
             -1;
    if (!(p->values[p->nvalues++] = dup_str(txt))) return say(err, errsz, "out of memory"), -1;
  }
  return 0;
}

// Does the command's --help text document the option --name?
static int help_has_option(const char* help, const char* name) {
  char opt[80];
  snprintf(opt, sizeof opt, "--%s", name);
  for (const char* s = help; (s = strstr(s, opt)); s += strlen(opt)) {
    char c = s[strlen(opt)];
    if ((s == help || s[-1] == ' ' || s[-1] == '[' || s[-1] == '\n') &&
        (c == ' ' || c == '\n' || c == '=' || c == ']' || c == 0))
      return 1;
  }
  return 0;
}

int sweep_check_params(const Sweep* sw, const char* help, char* err, size_t errsz) {
  for (int j = 0; j < sw->nparam; j++)
    if (!help_has_option(help, sw->param[j].name)) {
      say(err, errsz, "%s: unknown parameter '%s': 'sprung %s' has no option --%s (see sprung %s --help)",
          sw->spec_path, sw->param[j].name, sw->command, sw->param[j].name, sw->command);
      return -1;
    }
  return 0;
}

// splitmix64: a small, well-mixed generator for the Latin hypercube (reproducible by seed)
static uint64_t next_rand(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
static double unit_rand(uint64_t* s) { return (double)(next_rand(s) >> 11) * (1.0 / 9007199254740992.0); }

static uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const unsigned char* p = data;
  for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

// hash of what decides a point's result besides its parameters: the command, its fixed
// arguments, the contents of every file they name, and the sprung version
static void model_hash(Sweep* sw) {
  uint64_t h = 0xcbf29ce484222325ull;
  h = fnv1a(h, sw->command, strlen(sw->command) + 1);
  h = fnv1a(h, SPRUNG_VERSION_STRING, sizeof SPRUNG_VERSION_STRING);
  for (int i = 0; i < sw->nargs; i++) {
    h = fnv1a(h, sw->args[i], strlen(sw->args[i]) + 1);
    struct stat st;
    if (stat(sw->args[i], &st) == 0 && S_ISREG(st.st_mode)) {
      FILE* f = fopen(sw->args[i], "rb");
      char buf[65536];
      for (size_t r; f && (r = fread(buf, 1, sizeof buf, f)) > 0;) h = fnv1a(h, buf, r);
      if (f) fclose(f);
    }
  }
  snprintf(sw->model_hash, sizeof sw->model_hash, "%016llx", (unsigned long long)h);
}

static uint64_t fnv1a_file(uint64_t h, const char* path) {
  FILE* f = fopen(path, "rb");
  char buf[65536];
  for (size_t r; f && (r = fread(buf, 1, sizeof buf, f)) > 0;) h = fnv1a(h, buf, r);
  if (f) fclose(f);
  return h;
}

// ---------------------------------------------------------------- what the points read

static int add_input(Sweep* sw, const char* path) {
  for (int k = 0; k < sw->ninput; k++)
    if (!strcmp(sw->input[k], path)) return 0;
  char** in = realloc(sw->input, sizeof *in * (size_t)(sw->ninput + 1));
  if (!in) return -1;
  sw->input = in;
  if (!(in[sw->ninput] = dup_str(path))) return -1;
  sw->ninput++;
  return 0;
}

static int is_regular(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

// the models' warnings, while they are loaded only to list their files
static void quiet_log(sprLogLevel level, const char* message, void* user) { (void)level, (void)message, (void)user; }

static int looks_like_xml(const char* path) {
  FILE* f = fopen(path, "rb");
  int c = EOF;
  if (f) {
    while ((c = fgetc(f)) == ' ' || c == '\t' || c == '\n' || c == '\r' || c == 0xEF || c == 0xBB || c == 0xBF) {}
    fclose(f);
  }
  return c == '<';
}

// The hash of one file a point names (its bytes, and for a URDF or terrain file every file it
// names in turn), each added to sw->input. A model that does not load (the point will fail and
// say why) is hashed as its own bytes. Plugins are never loaded here.
static int hash_named_file(Sweep* sw, const char* path, int terrain, const char* package_path, uint64_t* out) {
  uint64_t h = fnv1a(0xcbf29ce484222325ull, path, strlen(path) + 1);
  h = fnv1a_file(h, path);
  if (add_input(sw, path)) return -1;
  sprSpec* s = NULL;
  if (terrain) {
    if ((s = spr_spec_new())) spr_spec_load_terrain(s, path); // its files are listed even when it fails
  } else if (looks_like_xml(path)) {
    sprUrdfOptions o = spr_urdf_options_default();
    o.package_path = package_path;
    char e[256];
    s = spr_urdf_load_opt(path, &o, e, sizeof e);
  }
  for (int k = 0; s && k < spr_spec_file_count(s); k++) {
    const char* f = spr_spec_file(s, k);
    h = fnv1a(h, f, strlen(f) + 1);
    h = fnv1a_file(h, f);
    if (add_input(sw, f)) return spr_spec_free(s), -1;
  }
  spr_spec_free(s);
  *out = h;
  return 0;
}

// the option an argument is the value of (args[i - 1] = "--terrain"), or its own "--terrain=FILE"
static const char* arg_value(const Sweep* sw, int i, const char* opt) {
  const size_t n = strlen(opt);
  if (!strncmp(sw->args[i], opt, n) && sw->args[i][n] == '=') return sw->args[i] + n + 1;
  if (i > 0 && !strcmp(sw->args[i - 1], opt)) return sw->args[i];
  return NULL;
}

// the commands' output options (sim --out, drop/walk --trace, --animate, --plot): a file they name is
// what a point writes, not what it reads, so it is no input (and its hash would change each run)
static const char* const kOutputOpts[] = {"--out", "--trace", "--animate", "--plot", "--csv", NULL};

static int is_output_opt(const char* opt) {
  for (int k = 0; kOutputOpts[k]; k++)
    if (!strcmp(opt, kOutputOpts[k])) return 1;
  return 0;
}

int sweep_hash_inputs(Sweep* sw, char* err, size_t errsz) {
  if (add_input(sw, sw->spec_path)) return say(err, errsz, "out of memory"), -1;
  spr_set_log(quiet_log, NULL); // the points print the models' warnings themselves
  const char* package_path = NULL;
  for (int i = 0; i < sw->nargs; i++)
    if (arg_value(sw, i, "--package-path")) package_path = arg_value(sw, i, "--package-path");
  uint64_t h = 0xcbf29ce484222325ull;
  h = fnv1a(h, sw->command, strlen(sw->command) + 1);
  h = fnv1a(h, SPRUNG_VERSION_STRING, sizeof SPRUNG_VERSION_STRING);
  int rc = 0;
  for (int i = 0; i < sw->nargs && !rc; i++) {
    h = fnv1a(h, sw->args[i], strlen(sw->args[i]) + 1);
    const char* terrain = arg_value(sw, i, "--terrain");
    const char* path = terrain ? terrain : sw->args[i];
    int written = 0;
    for (int k = 0; kOutputOpts[k]; k++) written |= arg_value(sw, i, kOutputOpts[k]) != NULL;
    uint64_t fh;
    if (!written && is_regular(path)) {
      rc = hash_named_file(sw, path, terrain != NULL, package_path, &fh);
      h = fnv1a(h, &fh, sizeof fh);
    }
  }
  snprintf(sw->model_hash, sizeof sw->model_hash, "%016llx", (unsigned long long)h);
  // a parameter's values may name files too (one model per point): each its own hash
  uint64_t* vh[SWEEP_MAX_PARAMS] = {NULL};
  int any = 0;
  for (int j = 0; j < sw->nparam && !rc; j++) {
    const SweepParam* p = &sw->param[j];
    char opt[72];
    snprintf(opt, sizeof opt, "--%s", p->name);
    if (is_output_opt(opt)) continue;
    for (int k = 0; k < p->nvalues && !rc; k++) {
      if (!is_regular(p->values[k])) continue;
      if (!vh[j] && !(vh[j] = calloc((size_t)p->nvalues, sizeof(uint64_t)))) rc = -1;
      if (!rc) rc = hash_named_file(sw, p->values[k], !strcmp(p->name, "terrain"), package_path, &vh[j][k]);
      any = 1;
    }
  }
  free(sw->point_hash);
  sw->point_hash = NULL;
  if (!rc && any && !(sw->point_hash = malloc(sizeof(uint64_t) * (size_t)(sw->npoint ? sw->npoint : 1)))) rc = -1;
  for (int i = 0; i < sw->npoint && sw->point_hash && !rc; i++) {
    uint64_t ph = h;
    for (int j = 0; j < sw->nparam; j++) {
      if (!vh[j]) continue;
      const char* v = sw->point_values[(size_t)i * sw->nparam + j];
      for (int k = 0; k < sw->param[j].nvalues; k++)
        if (sw->param[j].values[k] == v || !strcmp(sw->param[j].values[k], v)) {
          ph = fnv1a(ph, &vh[j][k], sizeof vh[j][k]);
          break;
        }
    }
    sw->point_hash[i] = ph;
  }
  for (int j = 0; j < SWEEP_MAX_PARAMS; j++) free(vh[j]);
  spr_set_log(NULL, NULL);
  if (rc) say(err, errsz, "out of memory");
  return rc;
}

void sweep_point_hash(const Sweep* sw, int i, char out[17]) {
  if (sw->point_hash && i >= 0 && i < sw->npoint)
    snprintf(out, 17, "%016llx", sw->point_hash[i]);
  else
    snprintf(out, 17, "%s", sw->model_hash);
}

static int same_file(const char* a, const char* b) {
  struct stat sa, sb;
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

const char* sweep_input_named(const Sweep* sw, const char* path) {
  if (!path) return NULL;
  if (!strcmp(path, sw->spec_path) || same_file(path, sw->spec_path)) return sw->spec_path;
  for (int k = 0; k < sw->ninput; k++)
    if (!strcmp(path, sw->input[k]) || same_file(path, sw->input[k])) return sw->input[k];
  return NULL;
}

static int hash_sprung_object(struct dl_phdr_info* info, size_t size, void* user) {
  (void)size;
  const char* slash = strrchr(info->dlpi_name, '/');
  if (!strncmp(slash ? slash + 1 : info->dlpi_name, "libsprung", 9)) {
    uint64_t* h = user;
    *h = fnv1a_file(*h, info->dlpi_name);
  }
  return 0;
}

// an in-process sweep (a study) runs this program's own code: its results also depend on the
// executable and the sprung libraries it loaded, so a rebuilt program does not read back the
// records of an older one (the version string alone does not change between builds)
static void code_hash(Sweep* sw) {
  uint64_t h = strtoull(sw->model_hash, NULL, 16);
  h = fnv1a_file(h, "/proc/self/exe");
  dl_iterate_phdr(hash_sprung_object, &h);
  snprintf(sw->model_hash, sizeof sw->model_hash, "%016llx", (unsigned long long)h);
}

typedef struct {
  uint64_t h;
  int i;
} PointHash;

static int by_hash(const void* a, const void* b) {
  const PointHash *x = a, *y = b;
  return x->h < y->h ? -1 : x->h > y->h ? 1 : x->i - y->i;
}

// A Latin hypercube over lists can draw one combination twice (more samples than combinations,
// or two strata rounding to one number): a point is known by its values, so that is an error.
static int lhs_unique(const Sweep* sw, char* err, size_t errsz) {
  const int np = sw->nparam, n = sw->npoint;
  PointHash* ph = malloc(sizeof *ph * (size_t)(n ? n : 1));
  if (!ph) return say(err, errsz, "out of memory"), -1;
  for (int i = 0; i < n; i++) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (int j = 0; j < np; j++) {
      const char* v = sw->point_values[(size_t)i * np + j];
      h = fnv1a(h, v, strlen(v) + 1);
    }
    ph[i] = (PointHash){h, i};
  }
  qsort(ph, (size_t)n, sizeof *ph, by_hash);
  for (int k = 0; k + 1 < n; k++) {
    for (int m = k + 1; m < n && ph[m].h == ph[k].h; m++) {
      int same = 1;
      for (int j = 0; j < np && same; j++)
        same = !strcmp(sw->point_values[(size_t)ph[k].i * np + j], sw->point_values[(size_t)ph[m].i * np + j]);
      if (!same) continue;
      char key[SWEEP_KEY_MAX];
      sweep_point_key(sw, ph[k].i, key, sizeof key);
      say(err, errsz,
          "%s: design.latin_hypercube: points %d and %d are the same point %.900s (%d samples from these lists "
          "and ranges repeat a combination): use fewer samples or ranges",
          sw->spec_path, ph[k].i, ph[m].i, key, n);
      free(ph);
      return -1;
    }
  }
  free(ph);
  return 0;
}

static int build_points(Sweep* sw, char* err, size_t errsz) {
  int np = sw->nparam;
  if (sw->lhs_samples > 0) {
    int n = sw->lhs_samples;
    sw->npoint = n;
    sw->point_values = calloc((size_t)n * (size_t)(np ? np : 1), sizeof(char*));
    int* perm = malloc(sizeof(int) * (size_t)n);
    if (!sw->point_values || !perm) return free(perm), say(err, errsz, "out of memory"), -1;
    uint64_t rng = sw->lhs_seed;
    char txt[64];
    for (int j = 0; j < np; j++) {
      SweepParam* p = &sw->param[j];
      for (int i = 0; i < n; i++) perm[i] = i;
      for (int i = n - 1; i > 0; i--) { // Fisher-Yates: one stratum per point per parameter
        int k = (int)(next_rand(&rng) % (uint64_t)(i + 1));
        int t = perm[i];
        perm[i] = perm[k];
        perm[k] = t;
      }
      for (int i = 0; i < n; i++) {
        double u = (perm[i] + unit_rand(&rng)) / n;
        if (p->lhs) {
          double v =
              p->lhs_log ? pow(10.0, log10(p->lo) + u * (log10(p->hi) - log10(p->lo))) : p->lo + u * (p->hi - p->lo);
          number_text(v, txt, sizeof txt);
        } else {
          int idx = (int)(u * p->nvalues);
          snprintf(txt, sizeof txt, "%s", p->values[idx < p->nvalues ? idx : p->nvalues - 1]);
        }
        if (!(sw->point_values[(size_t)i * np + j] = dup_str(txt)))
          return free(perm), say(err, errsz, "out of memory"), -1;
      }
    }
    free(perm);
    return lhs_unique(sw, err, errsz);
  }
  double total = 1;
  for (int j = 0; j < np; j++) {
    if (sw->param[j].lhs) {
      say(err, errsz,
          "parameters.%s: a range is sampled only by a Latin hypercube design (\"design\": "
          "{\"latin_hypercube\": {\"samples\": N, \"seed\": S}}); a grid needs a list, linspace or logspace",
          sw->param[j].name);
      return -1;
    }
    total *= sw->param[j].nvalues;
  }
  if (total > sw->max_points)
    return say(err, errsz, "the grid has %.0f points (at most %d)", total, sw->max_points), -1;
  int n = (int)total;
  sw->npoint = n;
  sw->point_values = calloc((size_t)n * (size_t)(np ? np : 1), sizeof(char*));
  if (!sw->point_values) return say(err, errsz, "out of memory"), -1;
  for (int i = 0; i < n; i++) { // the last parameter varies fastest
    int rest = i;
    for (int j = np - 1; j >= 0; j--) {
      int nv = sw->param[j].nvalues;
      sw->point_values[(size_t)i * np + j] = sw->param[j].values[rest % nv]; // borrowed
      rest /= nv;
    }
  }
  return 0;
}

// Does this argument of a point's command line name code to load? --plugin[=]PATH loads a
// shared object (its constructors run as it loads); --allow-plugins lets the model file load its
// own <sprung:plugin>. The option parser (cli/options.c) takes whole option names only.
static const char* names_code(const char* a) {
  static const char* const opts[] = {"--plugin", "--allow-plugins", NULL};
  for (int i = 0; opts[i]; i++) {
    size_t n = strlen(opts[i]);
    if (!strncmp(a, opts[i], n) && (a[n] == 0 || a[n] == '=')) return opts[i];
  }
  return NULL;
}

static void refuse_code(char* err, size_t errsz, const char* path, const char* where, const char* what) {
  say(err, errsz,
      "%s: %s names code to load (%s: %s, and a shared object runs its code as it loads); a spec is input like a "
      "model file, so code loads only when you say so: sprung sweep %s --allow-plugins",
      path, where, what, strcmp(what, "--plugin") ? "lets the model file load its plugins" : "loads a plugin", path);
}

int sweep_parse_spec(Sweep* sw, const char* path, const char* text, int flags, char* err, size_t errsz) {
  const int max_points = sw->max_points > 0 && sw->max_points < SWEEP_MAX_POINTS ? sw->max_points : SWEEP_MAX_POINTS;
  memset(sw, 0, sizeof *sw);
  sw->max_points = max_points;
  sw->timeout_s = SWEEP_DEFAULT_TIMEOUT;
  snprintf(sw->spec_path, sizeof sw->spec_path, "%s", path);
  if (!(sw->spec_text = dup_str(text))) return say(err, errsz, "out of memory"), -1;
  const char* where_end = NULL;
  cJSON* root = cJSON_ParseWithOpts(text, &where_end, 1);
  if (!root) {
    int line = 1;
    for (const char* c = text; where_end && c < where_end && *c; c++) line += *c == '\n';
    say(err, errsz, "%s:%d: not valid JSON", path, line);
    return -1;
  }
  int rc = -1;
  char where[160];
  static const char* const top[] = {"command",  "args",    "parameters", "design", "metrics",
                                    "database", "timeout", "comment",    NULL};
  if (!cJSON_IsObject(root)) {
    say(err, errsz, "%s: a sweep spec is a JSON object", path);
    goto done;
  }
  if (check_keys(root, path, top, err, errsz)) goto done;
  const cJSON* cmd = cJSON_GetObjectItemCaseSensitive(root, "command");
  if (!cJSON_IsString(cmd) || !cmd->valuestring[0] || strlen(cmd->valuestring) >= sizeof sw->command) {
    say(err, errsz, "%s: \"command\" must name a sprung command (drop, walk, sim, ...)", path);
    goto done;
  }
  for (const char* c = cmd->valuestring; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_' || (*c == '-' && c > cmd->valuestring))) {
      say(err, errsz, "%s: \"command\" must name a sprung command (drop, walk, sim, ...), not '%s'", path,
          cmd->valuestring);
      goto done;
    }
  if (!strcmp(cmd->valuestring, "sweep") || !strcmp(cmd->valuestring, "study")) {
    say(err, errsz, "%s: \"command\": '%s' cannot be swept (it has no single-run --json output)", path,
        cmd->valuestring);
    goto done;
  }
  snprintf(sw->command, sizeof sw->command, "%s", cmd->valuestring);
  const cJSON* args = cJSON_GetObjectItemCaseSensitive(root, "args");
  if (args) {
    if (!cJSON_IsArray(args)) {
      say(err, errsz, "%s: \"args\" must be a list of strings", path);
      goto done;
    }
    for (const cJSON* a = args->child; a; a = a->next) {
      if (!cJSON_IsString(a) || sw->nargs >= SWEEP_MAX_ARGS) {
        say(err, errsz, "%s: \"args\" must be a list of at most %d strings", path, SWEEP_MAX_ARGS);
        goto done;
      }
      if (!strcmp(a->valuestring, "--json")) continue; // always added
      const char* code = names_code(a->valuestring);
      if (code && !(flags & SWEEP_ALLOW_PLUGINS)) {
        char what[96];
        snprintf(what, sizeof what, "\"args\" item %d ('%.40s')", sw->nargs + 1, a->valuestring);
        refuse_code(err, errsz, path, what, code);
        goto done;
      }
      if (!(sw->args[sw->nargs++] = dup_str(a->valuestring))) goto done;
    }
  }
  // the design first: a grid's size is known (and capped) as its parameters are read
  const cJSON* design = cJSON_GetObjectItemCaseSensitive(root, "design");
  if (design && !(cJSON_IsString(design) && !strcmp(design->valuestring, "grid"))) {
    const cJSON* lhs = cJSON_IsObject(design) ? cJSON_GetObjectItemCaseSensitive(design, "latin_hypercube") : NULL;
    static const char* const dk[] = {"latin_hypercube", NULL};
    static const char* const lk[] = {"samples", "seed", NULL};
    if (!lhs || check_keys(design, "design", dk, err, errsz) || !cJSON_IsObject(lhs) ||
        check_keys(lhs, "design.latin_hypercube", lk, err, errsz)) {
      if (!*err)
        say(err, errsz, "%s: \"design\" is \"grid\" or {\"latin_hypercube\": {\"samples\": N, \"seed\": S}}", path);
      goto done;
    }
    const cJSON* ns = cJSON_GetObjectItemCaseSensitive(lhs, "samples");
    const cJSON* seed = cJSON_GetObjectItemCaseSensitive(lhs, "seed");
    if (!cJSON_IsNumber(ns) || ns->valuedouble != floor(ns->valuedouble) || ns->valuedouble < 1 ||
        ns->valuedouble > sw->max_points) {
      say(err, errsz, "%s: design.latin_hypercube.samples must be an integer from 1 to %d", path, sw->max_points);
      goto done;
    }
    // doubles hold every integer up to 2^53 exactly (and a larger one would overflow the cast)
    if (seed && (!cJSON_IsNumber(seed) || !(seed->valuedouble >= 0 && seed->valuedouble <= 9007199254740992.0) ||
                 seed->valuedouble != floor(seed->valuedouble))) {
      say(err, errsz, "%s: design.latin_hypercube.seed must be an integer from 0 to 2^53 (9007199254740992)", path);
      goto done;
    }
    sw->lhs_samples = (int)ns->valuedouble;
    sw->lhs_seed = seed ? (unsigned long long)seed->valuedouble : 1;
  }
  const cJSON* params = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  if (!cJSON_IsObject(params) || !params->child) {
    say(err, errsz, "%s: \"parameters\" must be an object with at least one option to vary", path);
    goto done;
  }
  double grid = 1;
  for (const cJSON* p = params->child; p; p = p->next) {
    if (sw->nparam >= SWEEP_MAX_PARAMS) {
      say(err, errsz, "%s: at most %d parameters", path, SWEEP_MAX_PARAMS);
      goto done;
    }
    SweepParam* sp = &sw->param[sw->nparam++];
    const char* name = p->string[0] == '-' && p->string[1] == '-' ? p->string + 2 : p->string;
    int plain = name[0] != 0 && name[0] != '-';
    for (const char* c = name; *c; c++)
      plain &=
          (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '-' || *c == '_';
    if (!plain || strlen(name) >= sizeof sp->name) {
      say(err, errsz, "%s: parameter name '%.80s' is not an option name (letters, digits, '-', under 64 characters)",
          path, p->string);
      goto done;
    }
    snprintf(sp->name, sizeof sp->name, "%s", name);
    column_name("p_", name, sp->column, sizeof sp->column);
    char opt[72];
    snprintf(opt, sizeof opt, "--%s", name);
    const char* code = names_code(opt);
    if (code && !(flags & SWEEP_ALLOW_PLUGINS)) {
      char what[96];
      snprintf(what, sizeof what, "the parameter '%s'", name);
      refuse_code(err, errsz, path, what, code);
      goto done;
    }
    for (int q = 0; q + 1 < sw->nparam; q++)
      if (!strcmp(sw->param[q].name, name) || !strcmp(sw->param[q].column, sp->column)) {
        say(err, errsz, "%s: parameter '%s' given twice%s", path, name,
            strcmp(sw->param[q].name, name) ? " (as '-' and '_': one column)" : "");
        goto done;
      }
    snprintf(where, sizeof where, "%s: parameters.%s", path, name);
    if (parse_param(sp, p, where, err, errsz)) goto done;
    if (!sw->lhs_samples && (grid *= sp->nvalues > 0 ? sp->nvalues : 1) > sw->max_points) {
      say(err, errsz, "%s: the grid has %.0f points up to parameters.%s (at most %d)", path, grid, name,
          sw->max_points);
      goto done;
    }
    for (int k = 0; k < sp->nvalues; k++) // a value starting with -- would be read as an option
      if ((code = names_code(sp->values[k])) && !(flags & SWEEP_ALLOW_PLUGINS)) {
        char what[128];
        snprintf(what, sizeof what, "parameters.%s's value '%.40s'", name, sp->values[k]);
        refuse_code(err, errsz, path, what, code);
        goto done;
      }
  }
  const cJSON* metrics = cJSON_GetObjectItemCaseSensitive(root, "metrics");
  if (!cJSON_IsArray(metrics) || cJSON_GetArraySize(metrics) == 0) {
    say(err, errsz, "%s: \"metrics\" must list at least one key of 'sprung %s --json' (e.g. \"peak_grf\")", path,
        sw->command);
    goto done;
  }
  for (const cJSON* m = metrics->child; m; m = m->next) {
    if (!cJSON_IsString(m) || !m->valuestring[0] || strlen(m->valuestring) >= sizeof sw->metric[0].path ||
        sw->nmetric >= SWEEP_MAX_METRICS) {
      say(err, errsz, "%s: \"metrics\" must be at most %d non-empty strings", path, SWEEP_MAX_METRICS);
      goto done;
    }
    SweepMetric* sm = &sw->metric[sw->nmetric++];
    snprintf(sm->path, sizeof sm->path, "%s", m->valuestring);
    column_name("m_", sm->path, sm->column, sizeof sm->column);
    for (int q = 0; q + 1 < sw->nmetric; q++)
      if (!strcmp(sw->metric[q].column, sm->column)) {
        say(err, errsz, "%s: metrics '%s' and '%s' would share the column %s", path, sw->metric[q].path, sm->path,
            sm->column);
        goto done;
      }
  }
  const cJSON* db = cJSON_GetObjectItemCaseSensitive(root, "database");
  if (db && (!cJSON_IsString(db) || !db->valuestring[0])) {
    say(err, errsz, "%s: \"database\" must be a file name", path);
    goto done;
  }
  if (db && db->valuestring[0] == '/')
    snprintf(sw->database, sizeof sw->database, "%s", db->valuestring);
  else {
    // relative to the spec's folder; default: the spec's name with .db
    const char* slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    if (db)
      snprintf(sw->database, sizeof sw->database, "%.*s%s", dirlen, path, db->valuestring);
    else {
      const char* dot = strrchr(path, '.');
      int stem = dot && dot > (slash ? slash : path) ? (int)(dot - path) : (int)strlen(path);
      snprintf(sw->database, sizeof sw->database, "%.*s.db", stem, path);
    }
  }
  const cJSON* to = cJSON_GetObjectItemCaseSensitive(root, "timeout");
  if (to) {
    if (!cJSON_IsNumber(to) || !(to->valuedouble >= 0) || to->valuedouble > SWEEP_MAX_TIMEOUT) {
      say(err, errsz, "%s: \"timeout\" is a point's wall-time limit in seconds, from 0 (none) to %.0f", path,
          SWEEP_MAX_TIMEOUT);
      goto done;
    }
    sw->timeout_s = to->valuedouble;
  }
  if (build_points(sw, err, errsz)) goto done;
  rc = 0;
done:
  cJSON_Delete(root);
  return rc;
}

int sweep_parse(Sweep* sw, const char* path, const char* text, const char* exe, int flags, char* err, size_t errsz) {
  memset(sw, 0, sizeof *sw);
  if (sweep_parse_spec(sw, path, text, flags, err, errsz)) return -1;
  char* argv[] = {(char*)exe, sw->command, (char*)"--help", NULL};
  char *out, *etext;
  int code, timed_out;
  double wall;
  if (run_child(argv, 60, &out, &etext, &code, &wall, &timed_out) || code != 0) {
    say(err, errsz, "%s: 'sprung %s --help' failed (exit %d): is '%s' a sprung command?", path, sw->command, code,
        sw->command);
    free(out), free(etext);
    return -1;
  }
  int rc = sweep_check_params(sw, out, err, errsz);
  free(out), free(etext);
  return rc;
}

int sweep_load(Sweep* sw, const char* path, const char* exe, int flags, char* err, size_t errsz) {
  memset(sw, 0, sizeof *sw);
  char* text = read_file(path, err, errsz);
  if (!text) return -1;
  int rc = sweep_parse(sw, path, text, exe, flags, err, errsz);
  free(text);
  return rc;
}

void sweep_free(Sweep* sw) {
  if (sw->point_values && (sw->lhs_samples > 0 || sw->own_values))
    for (size_t i = 0; i < (size_t)sw->npoint * (size_t)sw->nparam; i++) free(sw->point_values[i]);
  free(sw->point_values);
  for (int j = 0; j < sw->nparam; j++) {
    for (int k = 0; k < sw->param[j].nvalues; k++) free(sw->param[j].values[k]);
    free(sw->param[j].values);
  }
  for (int i = 0; i < sw->nargs; i++) free(sw->args[i]);
  for (int k = 0; k < sw->ninput; k++) free(sw->input[k]);
  free(sw->input);
  free(sw->point_hash);
  free(sw->spec_text);
  memset(sw, 0, sizeof *sw);
}

int sweep_define(Sweep* sw, const char* command, const char* database, int nparam, const char* const* names, int nargs,
                 const char* const* args, char* err, size_t errsz) {
  memset(sw, 0, sizeof *sw);
  if (nparam < 1 || nparam > SWEEP_MAX_PARAMS || nargs < 0 || nargs > SWEEP_MAX_ARGS)
    return say(err, errsz, "%s: %d parameters and %d arguments (at most %d and %d)", command, nparam, nargs,
               SWEEP_MAX_PARAMS, SWEEP_MAX_ARGS),
           -1;
  snprintf(sw->command, sizeof sw->command, "%s", command);
  snprintf(sw->spec_path, sizeof sw->spec_path, "%s", command);
  snprintf(sw->database, sizeof sw->database, "%s", database);
  sw->own_values = 1;
  if (!(sw->spec_text = dup_str(command))) return say(err, errsz, "out of memory"), -1;
  for (int j = 0; j < nparam; j++) {
    snprintf(sw->param[j].name, sizeof sw->param[j].name, "%s", names[j]);
    column_name("p_", names[j], sw->param[j].column, sizeof sw->param[j].column);
  }
  sw->nparam = nparam;
  for (; sw->nargs < nargs; sw->nargs++)
    if (!(sw->args[sw->nargs] = dup_str(args[sw->nargs]))) return say(err, errsz, "out of memory"), -1;
  model_hash(sw);
  code_hash(sw);
  sw->cache = 1;
  return 0;
}

int sweep_add_point(Sweep* sw, const char* const* values) {
  if (sw->npoint >= SWEEP_MAX_POINTS) return -1;
  if (sw->npoint == sw->point_cap) {
    int cap = sw->point_cap ? 2 * sw->point_cap : 64;
    char** pv = realloc(sw->point_values, (size_t)cap * (size_t)sw->nparam * sizeof *pv);
    if (!pv) return -1;
    sw->point_values = pv;
    sw->point_cap = cap;
  }
  char** row = sw->point_values + (size_t)sw->npoint * (size_t)sw->nparam;
  for (int j = 0; j < sw->nparam; j++)
    if (!(row[j] = dup_str(values[j]))) {
      while (j-- > 0) free(row[j]);
      return -1;
    }
  return sw->npoint++;
}

void sweep_point_argv(const Sweep* sw, int i, const char* exe, char** argv) {
  int k = 0;
  static char json[] = "--json";
  argv[k++] = (char*)exe;
  argv[k++] = (char*)sw->command;
  for (int a = 0; a < sw->nargs; a++) argv[k++] = sw->args[a];
  // "--name" strings live in the params (name is preceded by nothing): build them once per call
  // in a thread-local buffer so argv can point at them
  static __thread char opts[SWEEP_MAX_PARAMS][68];
  for (int j = 0; j < sw->nparam; j++) {
    snprintf(opts[j], sizeof opts[j], "--%s", sw->param[j].name);
    argv[k++] = opts[j];
    argv[k++] = sw->point_values[(size_t)i * sw->nparam + j];
  }
  argv[k++] = json;
  argv[k] = NULL;
}

void sweep_point_key(const Sweep* sw, int i, char* out, size_t n) {
  cJSON* o = cJSON_CreateObject();
  for (int j = 0; j < sw->nparam; j++) sj_add_str(o, sw->param[j].name, sw->point_values[(size_t)i * sw->nparam + j]);
  sj_snprint(o, 0, out, n); // "" when out of memory: no point matches it
  cJSON_Delete(o);
}

// ---------------------------------------------------------------- running a point

static void last_line(const char* text, char* out, size_t n) {
  const char* end = text + strlen(text);
  while (end > text && (end[-1] == '\n' || end[-1] == '\r' || end[-1] == ' ')) end--;
  const char* start = end;
  while (start > text && start[-1] != '\n') start--;
  snprintf(out, n, "%.*s", (int)(end - start), start);
}

void sweep_run_point(const Sweep* sw, int i, const char* exe, SweepResult* r) {
  memset(r, 0, sizeof *r);
  char* argv[SWEEP_MAX_ARGS + 2 * SWEEP_MAX_PARAMS + 4];
  sweep_point_argv(sw, i, exe, argv);
  char *out = NULL, *etext = NULL;
  if (run_child(argv, sw->timeout_s, &out, &etext, &r->exit_code, &r->wall_s, &r->timed_out)) {
    say(r->error, sizeof r->error, "could not run '%s %s': %s", exe, sw->command, strerror(errno));
    free(out), free(etext);
    return;
  }
  if (r->timed_out) {
    say(r->error, sizeof r->error,
        "timeout: still running after the limit of %g s (\"timeout\" in the spec), killed with its process group",
        sw->timeout_s);
    free(out), free(etext);
    return;
  }
  if (r->exit_code != 0) {
    char line[900];
    last_line(etext, line, sizeof line);
    if (r->exit_code > 128)
      say(r->error, sizeof r->error, "killed by signal %d: %s", r->exit_code - 128, line);
    else
      say(r->error, sizeof r->error, "exit %d: %s", r->exit_code, line[0] ? line : "(no message)");
    free(out), free(etext);
    return;
  }
  free(etext);
  // the JSON object is the command's standard output (its first '{' to the end)
  char* brace = strchr(out, '{');
  cJSON* j = brace ? cJSON_Parse(brace) : NULL;
  if (!j || !cJSON_IsObject(j)) {
    say(r->error, sizeof r->error, "'sprung %s --json' printed no JSON object", sw->command);
    cJSON_Delete(j);
    free(out);
    return;
  }
  cJSON_Delete(j);
  if (brace != out) memmove(out, brace, strlen(brace) + 1);
  r->json = out;
  r->ok = 1;
}

void sweep_result_free(SweepResult* r) {
  free(r->json);
  r->json = NULL;
}

// ---------------------------------------------------------------- the database

struct SweepDb {
  sqlite3* db;
  sqlite3_stmt* done;
  sqlite3_stmt* insert;
  sqlite3_stmt* fetch;
};

static int exec_sql(sqlite3* db, const char* sql, char* err, size_t errsz) {
  char* msg = NULL;
  if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
    say(err, errsz, "sqlite: %s", msg ? msg : sqlite3_errmsg(db));
    sqlite3_free(msg);
    return -1;
  }
  return 0;
}

// the sweep's identity: a database holds one sweep (its command, arguments, model and metrics)
// A spec's points are checked one by one against the hash of the files each reads (a row of
// another hash runs again), so its signature leaves the hash out; a study's database is dropped
// whole when this build's code hash changes.
static void signature(const Sweep* sw, char* out, size_t n) {
  size_t k = sw->cache ? (size_t)snprintf(out, n, "command=%s model=%s args=", sw->command, sw->model_hash)
                       : (size_t)snprintf(out, n, "command=%s args=", sw->command);
  for (int i = 0; i < sw->nargs && k < n; i++) k += (size_t)snprintf(out + k, n - k, "%s%s", i ? " " : "", sw->args[i]);
  if (k < n) k += (size_t)snprintf(out + k, n - k, " params=");
  for (int j = 0; j < sw->nparam && k < n; j++)
    k += (size_t)snprintf(out + k, n - k, "%s%s", j ? "," : "", sw->param[j].name);
  if (k < n) k += (size_t)snprintf(out + k, n - k, " metrics=");
  for (int m = 0; m < sw->nmetric && k < n; m++)
    k += (size_t)snprintf(out + k, n - k, "%s%s", m ? "," : "", sw->metric[m].path);
}

SweepDb* sweep_db_open(const Sweep* sw, char* err, size_t errsz) {
  SweepDb* d = calloc(1, sizeof *d);
  if (!d) return say(err, errsz, "out of memory"), NULL;
  if (sqlite3_open(sw->database, &d->db) != SQLITE_OK) {
    say(err, errsz, "cannot open the database '%s': %s", sw->database, sqlite3_errmsg(d->db));
    sweep_db_close(d);
    return NULL;
  }
  sqlite3_busy_timeout(d->db, 10000);
  char sql[16384], sig[4096];
  if (exec_sql(d->db,
               "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"
               "CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT);",
               err, errsz)) {
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", err);
    say(err, errsz, "database '%s': %s", sw->database, tmp);
    sweep_db_close(d);
    return NULL;
  }
  signature(sw, sig, sizeof sig);
  // the signature recorded, copied out so no statement is pending when the table is dropped
  char old[4096] = "";
  int have_old = 0;
  sqlite3_stmt* st = NULL;
  sqlite3_prepare_v2(d->db, "SELECT value FROM sweep WHERE key = 'signature'", -1, &st, NULL);
  if (st && sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0)) {
    snprintf(old, sizeof old, "%s", (const char*)sqlite3_column_text(st, 0));
    have_old = 1;
  }
  sqlite3_finalize(st);
  char* model = have_old && !sw->cache ? strstr(old, " model=") : NULL;
  if (model && strlen(model) >= 24 && model[23] == ' ') // an older sweep's: the hash was global then
    memmove(model, model + 23, strlen(model + 23) + 1);
  if (have_old && strcmp(old, sig)) {
    sqlite3_stmt* cnt = NULL;
    int rows = 0;
    if (sqlite3_prepare_v2(d->db, "SELECT count(*) FROM runs", -1, &cnt, NULL) == SQLITE_OK &&
        sqlite3_step(cnt) == SQLITE_ROW)
      rows = sqlite3_column_int(cnt, 0);
    sqlite3_finalize(cnt);
    if (rows > 0 && sw->cache) {
      // a study's database is a cache of this program's own runs: another build's are stale
      fprintf(stderr, "sprung: %s was recorded by another build or setting of '%s': running every point again\n",
              sw->database, sw->command);
      rows = 0;
    }
    if (rows == 0) {
      // nothing (valid) recorded yet (e.g. the spec was corrected after an unknown metric): start anew
      if (exec_sql(d->db, "DROP TABLE IF EXISTS runs", err, errsz)) {
        sweep_db_close(d);
        return NULL;
      }
    } else {
      say(err, errsz,
          "the database '%s' holds another sweep (%s); this spec is (%s): give it another \"database\" or --db",
          sw->database, old, sig);
      sweep_db_close(d);
      return NULL;
    }
  }
  size_t k = (size_t)snprintf(sql, sizeof sql,
                              "CREATE TABLE IF NOT EXISTS runs (point INTEGER NOT NULL, key TEXT NOT NULL UNIQUE");
  for (int j = 0; j < sw->nparam; j++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", sw->param[j].column);
  for (int m = 0; m < sw->nmetric; m++)
    k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", sw->metric[m].column);
  snprintf(sql + k, sizeof sql - k,
           ", status TEXT NOT NULL, error TEXT, exit_code INTEGER, wall_s REAL, version TEXT, "
           "model_hash TEXT, json TEXT, finished TEXT);");
  if (exec_sql(d->db, sql, err, errsz)) {
    sweep_db_close(d);
    return NULL;
  }
  sqlite3_prepare_v2(
      d->db, "INSERT OR REPLACE INTO sweep (key, value) VALUES ('signature', ?1), ('spec', ?2), ('command', ?3)", -1,
      &st, NULL);
  if (st) {
    sqlite3_bind_text(st, 1, sig, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, sw->spec_text, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 3, sw->command, -1, SQLITE_TRANSIENT);
    sqlite3_step(st);
    sqlite3_finalize(st);
  }
  // OR REPLACE: the row of a point whose files changed since (sweep_db_done: 2) is replaced
  k = (size_t)snprintf(sql, sizeof sql, "INSERT OR REPLACE INTO runs (point, key");
  for (int j = 0; j < sw->nparam; j++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", sw->param[j].column);
  for (int m = 0; m < sw->nmetric; m++)
    k += (size_t)snprintf(sql + k, sizeof sql - k, ", \"%s\"", sw->metric[m].column);
  k += (size_t)snprintf(sql + k, sizeof sql - k,
                        ", status, error, exit_code, wall_s, version, model_hash, json, finished) VALUES (?, ?");
  for (int c = 0; c < sw->nparam + sw->nmetric + 7; c++) k += (size_t)snprintf(sql + k, sizeof sql - k, ", ?");
  snprintf(sql + k, sizeof sql - k, ", strftime('%%Y-%%m-%%dT%%H:%%M:%%fZ','now'))");
  if (sqlite3_prepare_v2(d->db, sql, -1, &d->insert, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(d->db, "SELECT model_hash FROM runs WHERE key = ?", -1, &d->done, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(d->db, "SELECT status, error, json FROM runs WHERE key = ?", -1, &d->fetch, NULL) !=
          SQLITE_OK) {
    say(err, errsz, "database '%s': %s (was it made by an older sweep with other columns?)", sw->database,
        sqlite3_errmsg(d->db));
    sweep_db_close(d);
    return NULL;
  }
  return d;
}

int sweep_db_done(SweepDb* d, const Sweep* sw, int i) {
  char key[SWEEP_KEY_MAX];
  sweep_point_key(sw, i, key, sizeof key);
  sqlite3_reset(d->done);
  sqlite3_bind_text(d->done, 1, key, -1, SQLITE_TRANSIENT);
  int rc = sqlite3_step(d->done);
  if (rc != SQLITE_ROW) return rc == SQLITE_DONE ? 0 : -1;
  char hash[17];
  sweep_point_hash(sw, i, hash);
  const char* was = (const char*)sqlite3_column_text(d->done, 0);
  return was && !strcmp(was, hash) ? 1 : 2;
}

static const cJSON* json_path(const cJSON* j, const char* path) {
  char seg[128];
  const char* p = path;
  while (j && *p) {
    const char* dot = strchr(p, '.');
    size_t n = dot ? (size_t)(dot - p) : strlen(p);
    if (n >= sizeof seg) return NULL;
    memcpy(seg, p, n);
    seg[n] = 0;
    if (cJSON_IsArray(j)) {
      char* end;
      long idx = strtol(seg, &end, 10);
      j = (*seg && !*end && idx >= 0) ? cJSON_GetArrayItem(j, (int)idx) : NULL;
    } else {
      j = cJSON_GetObjectItemCaseSensitive(j, seg);
    }
    p += n + (dot ? 1 : 0);
  }
  return j;
}

static void bind_param(sqlite3_stmt* st, int col, const char* text) {
  char* end;
  double v = strtod(text, &end);
  if (*text && !*end && isfinite(v))
    sqlite3_bind_double(st, col, v);
  else
    sqlite3_bind_text(st, col, text, -1, SQLITE_TRANSIENT);
}

int sweep_db_record(SweepDb* d, const Sweep* sw, int i, SweepResult* r, char* err, size_t errsz) {
  char key[SWEEP_KEY_MAX];
  sweep_point_key(sw, i, key, sizeof key);
  cJSON* j = r->ok && sw->nmetric > 0 ? cJSON_Parse(r->json) : NULL; // for the metrics' columns only
  int missing = -1;
  for (int m = 0; j && m < sw->nmetric; m++)
    if (!json_path(j, sw->metric[m].path)) {
      missing = m;
      break;
    }
  if (missing >= 0) {
    char keys[512] = "";
    for (const cJSON* c = j->child; c; c = c->next) {
      strncat(keys, c != j->child ? ", " : "", sizeof keys - strlen(keys) - 1);
      strncat(keys, c->string, sizeof keys - strlen(keys) - 1);
    }
    say(err, errsz,
        "unknown metric '%s': not in the output of 'sprung %s --json' (its keys: %s; nested keys as a.b, "
        "list items as a.0.b)",
        sw->metric[missing].path, sw->command, keys);
    cJSON_Delete(j);
    return -2;
  }
  sqlite3_stmt* st = d->insert;
  sqlite3_reset(st);
  sqlite3_clear_bindings(st);
  int c = 1;
  sqlite3_bind_int(st, c++, i);
  sqlite3_bind_text(st, c++, key, -1, SQLITE_TRANSIENT);
  for (int q = 0; q < sw->nparam; q++) bind_param(st, c++, sw->point_values[(size_t)i * sw->nparam + q]);
  for (int m = 0; m < sw->nmetric; m++, c++) {
    const cJSON* v = j ? json_path(j, sw->metric[m].path) : NULL;
    if (!v || cJSON_IsNull(v))
      sqlite3_bind_null(st, c);
    else if (cJSON_IsNumber(v))
      sqlite3_bind_double(st, c, v->valuedouble);
    else if (cJSON_IsBool(v))
      sqlite3_bind_int(st, c, cJSON_IsTrue(v));
    else if (cJSON_IsString(v))
      sqlite3_bind_text(st, c, v->valuestring, -1, SQLITE_TRANSIENT);
    else {
      char* txt = cJSON_PrintUnformatted(v);
      sqlite3_bind_text(st, c, txt ? txt : "", -1, SQLITE_TRANSIENT);
      free(txt);
    }
  }
  cJSON_Delete(j);
  sqlite3_bind_text(st, c++, r->ok ? "ok" : r->timed_out ? "timeout" : "failed", -1, SQLITE_STATIC);
  if (r->ok)
    sqlite3_bind_null(st, c++);
  else
    sqlite3_bind_text(st, c++, r->error, -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(st, c++, r->exit_code);
  sqlite3_bind_double(st, c++, r->wall_s);
  sqlite3_bind_text(st, c++, SPRUNG_VERSION_STRING, -1, SQLITE_STATIC);
  char hash[17];
  sweep_point_hash(sw, i, hash);
  sqlite3_bind_text(st, c++, hash, -1, SQLITE_TRANSIENT);
  if (r->json)
    sqlite3_bind_text(st, c++, r->json, -1, SQLITE_TRANSIENT);
  else
    sqlite3_bind_null(st, c++);
  int rc = sqlite3_step(st); // autocommit: the row is durable when this returns
  if (rc != SQLITE_DONE) {
    say(err, errsz, "database '%s': %s", sw->database, sqlite3_errmsg(d->db));
    return -1;
  }
  return 0;
}

int sweep_db_forget_failed(SweepDb* d) {
  return sqlite3_exec(d->db, "DELETE FROM runs WHERE status != 'ok'", NULL, NULL, NULL) == SQLITE_OK ? 0 : -1;
}

int sweep_db_forget_timeouts(SweepDb* d) {
  return sqlite3_exec(d->db, "DELETE FROM runs WHERE status = 'timeout'", NULL, NULL, NULL) == SQLITE_OK ? 0 : -1;
}

int sweep_db_count_timeouts(SweepDb* d) {
  sqlite3_stmt* st = NULL;
  int n = -1;
  if (sqlite3_prepare_v2(d->db, "SELECT count(*) FROM runs WHERE status = 'timeout'", -1, &st, NULL) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    n = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  return n;
}

int sweep_db_count_failed(SweepDb* d) {
  sqlite3_stmt* st = NULL;
  int n = -1;
  if (sqlite3_prepare_v2(d->db, "SELECT count(*) FROM runs WHERE status != 'ok'", -1, &st, NULL) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    n = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  return n;
}

int sweep_db_fetch(SweepDb* d, const Sweep* sw, int i, char** json, char* error, size_t n) {
  char key[SWEEP_KEY_MAX];
  sweep_point_key(sw, i, key, sizeof key);
  *json = NULL;
  sqlite3_reset(d->fetch);
  sqlite3_bind_text(d->fetch, 1, key, -1, SQLITE_TRANSIENT);
  int rc = sqlite3_step(d->fetch);
  if (rc != SQLITE_ROW) {
    if (rc == SQLITE_DONE)
      say(error, n, "point %s is not in '%s'", key, sw->database);
    else
      say(error, n, "database '%s': %s", sw->database, sqlite3_errmsg(d->db));
    return -1;
  }
  const char* status = (const char*)sqlite3_column_text(d->fetch, 0);
  const char* text = (const char*)sqlite3_column_text(d->fetch, 2);
  if (status && !strcmp(status, "ok") && text) {
    if (!(*json = dup_str(text))) return say(error, n, "out of memory"), -1;
    return 1;
  }
  const char* e = (const char*)sqlite3_column_text(d->fetch, 1);
  say(error, n, "%s", e ? e : "failed (no message recorded)");
  return 0;
}

void sweep_db_close(SweepDb* d) {
  if (!d) return;
  sqlite3_finalize(d->done);
  sqlite3_finalize(d->insert);
  sqlite3_finalize(d->fetch);
  if (d->db) sqlite3_close(d->db);
  free(d);
}

// ---------------------------------------------------------------- progress

void sweep_progress_start(SweepProgress* p, int total, int skipped) {
  memset(p, 0, sizeof *p);
  p->enabled = isatty(2);
  p->total = total;
  p->skipped = skipped;
  p->t0 = p->last = now_s();
}

static void progress_print(SweepProgress* p, int final) {
  double el = now_s() - p->t0;
  int pending = p->total - p->skipped;
  double rate = el > 0 ? p->done / el : 0;
  double eta = rate > 0 ? (pending - p->done) / rate : NAN;
  fprintf(stderr, "\r[%d/%d] %.2f points/s, ETA %s%.0f s, %d failed%s%s", p->done + p->skipped, p->total, rate,
          isfinite(eta) ? "" : "? ", isfinite(eta) ? eta : 0.0, p->failed, p->skipped ? " (resumed)" : "",
          final ? "\n" : "   ");
  fflush(stderr);
}

void sweep_progress_update(SweepProgress* p, int ok) {
  p->done++;
  p->failed += !ok;
  if (!p->enabled) return;
  double t = now_s();
  if (t - p->last < 0.2 && p->done + p->skipped < p->total) return;
  p->last = t;
  progress_print(p, 0);
}

void sweep_progress_end(SweepProgress* p) {
  if (p->enabled) progress_print(p, 1);
}

// ---------------------------------------------------------------- the thread pool

typedef struct {
  const Sweep* sw;
  SweepDb* db;
  SweepExec* x;
  int* pending;
  int npending, next;
  int fatal;
  char fatal_msg[1024];
  SweepProgress progress;
  pthread_mutex_t lock;
} Pool;

static void* pool_worker(void* arg) {
  Pool* p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    int k = p->fatal || p->next >= p->npending ? -1 : p->next++;
    pthread_mutex_unlock(&p->lock);
    if (k < 0) return NULL;
    SweepResult r;
    if (p->x->runner) {
      memset(&r, 0, sizeof r);
      double t0 = now_s();
      p->x->runner(p->sw, p->pending[k], p->x->user, &r);
      r.wall_s = now_s() - t0;
      if (r.ok && !r.json) {
        r.ok = 0;
        say(r.error, sizeof r.error, "the point produced no JSON (out of memory?)");
      }
      if (!r.ok) r.exit_code = 1;
    } else {
      sweep_run_point(p->sw, p->pending[k], p->x->exe, &r);
    }
    pthread_mutex_lock(&p->lock);
    char err[1024];
    int rc = p->fatal ? 0 : sweep_db_record(p->db, p->sw, p->pending[k], &r, err, sizeof err);
    if (rc) {
      p->fatal = rc;
      snprintf(p->fatal_msg, sizeof p->fatal_msg, "%s", err);
    } else {
      sweep_progress_update(&p->progress, r.ok);
    }
    pthread_mutex_unlock(&p->lock);
    sweep_result_free(&r);
  }
}

int sweep_execute(const Sweep* sw, SweepDb* db, SweepExec* x, char* err, size_t errsz) {
  Pool p;
  memset(&p, 0, sizeof p);
  p.sw = sw;
  p.db = db;
  p.x = x;
  x->ran = x->skipped = x->stale = 0;
  p.pending = malloc(sizeof(int) * (size_t)(sw->npoint ? sw->npoint : 1));
  if (!p.pending) return say(err, errsz, "out of memory"), -1;
  for (int i = 0; i < sw->npoint; i++) {
    int done = sweep_db_done(db, sw, i);
    if (done < 0) {
      say(err, errsz, "cannot read the database '%s'", sw->database);
      free(p.pending);
      return -1;
    }
    if (done != 1) p.pending[p.npending++] = i;
    x->stale += done == 2;
  }
  if (sw->cost) // costliest first, stable (insertion: the studies' sweeps are small)
    for (int a = 1; a < p.npending; a++) {
      const int k = p.pending[a];
      int b = a;
      for (; b > 0 && sw->cost[p.pending[b - 1]] < sw->cost[k]; b--) p.pending[b] = p.pending[b - 1];
      p.pending[b] = k;
    }
  pthread_mutex_init(&p.lock, NULL);
  sweep_progress_start(&p.progress, sw->npoint, sw->npoint - p.npending);
  int jobs = x->jobs < 1 ? 1 : x->jobs > 1024 ? 1024 : x->jobs;
  int nthreads = jobs < p.npending ? jobs : p.npending, started = 0;
  pthread_t th[1024];
  for (int t = 0; t < nthreads; t++)
    if (pthread_create(&th[started], NULL, pool_worker, &p) == 0) started++;
  if (nthreads > 0 && started == 0) pool_worker(&p);
  for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
  sweep_progress_end(&p.progress);
  pthread_mutex_destroy(&p.lock);
  x->ran = p.progress.done;
  x->skipped = sw->npoint - p.npending;
  free(p.pending);
  if (p.fatal) {
    say(err, errsz, "%s", p.fatal_msg);
    return p.fatal;
  }
  return 0;
}
