"""Build sprung's CFFI extension module (sprung._sprung): API mode, compiled against the C
headers and linked to libsprung and libsprung_models.

Why CFFI in API (out-of-line) mode: the declarations come from sprung's own headers, run through
the C preprocessor, so the binding never drifts from the C API and needs no hand-kept list; the
compiled module calls C directly (a call costs ~0.1 us, where ABI mode's libffi costs ~1 us),
releases the GIL on every call, and CFFI is a Debian package (python3-cffi).

    python3 build_ffi.py --include DIR [--include DIR] --libdir DIR --out DIR [--rpath PATH]
(CMake runs this; for `pip install ./python`, setup.py names ffi_for_setup in cffi_modules).
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

import cffi

# the headers the binding covers: the engine's and the models layer's public API
HEADERS = ["sprung/sprung.h", "sprung/events.h", "sprung/asat.h", "sprung/tendon.h", "sprung/linalg.h",
           "sprung/robots/robots.h", "sprung/robots/standard_man.h", "sprung/robots/report.h",
           "sprung/robots/register.h", "sprung/analysis/drop_any.h"]

# C helpers compiled into the module: loops that should not cross into Python per step
SOURCE_EXTRA = r"""
#include <time.h>
static double sprpy_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
/* The per-Data "in use" flag of the binding (an unsigned long the Data owns): 0 when free, else
   the pthread_self() of the thread inside a call. Taken by compare-and-swap in C, so step() needs
   no Python lock; the owner's id in it tells, after an exception, whether the thread still holds it. */
#include <limits.h>
#include <pthread.h>
#define SPRPY_BUSY LONG_MIN
static unsigned long sprpy_self(void) { return (unsigned long)pthread_self(); }
/* 1: taken now (release it), 2: this thread holds it already (a re-entry: do not release), 0: another thread does */
static int sprpy_acquire(unsigned long* flag) {
  unsigned long free_ = 0, me = sprpy_self();
  if (__atomic_compare_exchange_n(flag, &free_, me, 0, __ATOMIC_ACQUIRE, __ATOMIC_RELAXED)) return 1;
  return free_ == me ? 2 : 0;
}
static void sprpy_release(unsigned long* flag) { __atomic_store_n(flag, 0UL, __ATOMIC_RELEASE); }
/* release it if this thread holds it (after an exception in Python) */
static void sprpy_release_mine(unsigned long* flag) {
  unsigned long me = sprpy_self();
  __atomic_compare_exchange_n(flag, &me, 0UL, 0, __ATOMIC_RELEASE, __ATOMIC_RELAXED);
}
/* Up to n steps, returning once about `seconds` of wall time have passed, so that Python runs its
   signal handlers (Ctrl-C) between two calls: the steps done (>= 1 when n >= 1), -1 - k when step
   k failed, SPRPY_BUSY when another thread holds the flag. The flag is taken (or already held by
   this thread) and released on return unless the call returns early (fewer than n steps done, no
   error): then the caller holds it for the calls that go on. The clock is read on a geometric
   schedule (after the first step, then each time a quarter of the time left is predicted to be used
   up): a handful of reads per call, whatever the step costs, instead of one per step. */
static long sprpy_step_for(const sprModel* m, sprData* d, long n, double seconds, unsigned long* flag) {
  /* (a re-entry of the holding thread, from a signal handler between slices, steps and releases
     it; the interrupted call takes it again at its next slice) */
  if (!sprpy_acquire(flag)) return SPRPY_BUSY;
  long done = n;
  if (n == 1) { /* step(): no clock to read */
    done = spr_step(m, d) == SPR_OK ? 1 : -1;
  } else {
    const double t0 = sprpy_now();
    long check = 1;
    for (long k = 0; k < n; k++) {
      if (spr_step(m, d) != SPR_OK) {
        done = -1 - k;
        break;
      }
      if (k + 1 == check) {
        const double el = sprpy_now() - t0;
        if (el >= seconds) return k + 1; /* early: the caller holds the flag */
        const double per = el / (double)(k + 1);
        const double more = per > 0 ? 0.25 * (seconds - el) / per : (double)(k + 1);
        check = k + 1 + (more < 1 ? 1 : more > 1e9 ? 1000000000L : (long)more);
      }
    }
  }
  sprpy_release(flag);
  return done;
}
/* a step hook (spr_drop_any's) that asks Python every SPRPY_POLL_SECONDS of wall time whether
   to go on: sprpy_py_poll takes the GIL, where pending signal handlers run (a KeyboardInterrupt
   makes it return 1, which stops the run at a step boundary). user: a double, the next poll's
   time (0 at the start). */
#define SPRPY_POLL_SECONDS 0.05
static int sprpy_py_poll(void); /* extern "Python": cffi defines it after this source */
static int sprpy_poll_hook(const sprModel* m, sprData* d, void* user) {
  double* next = (double*)user;
  (void)m;
  (void)d;
  const double now = sprpy_now();
  if (now < *next) return 0;
  *next = now + SPRPY_POLL_SECONDS;
  return sprpy_py_poll();
}
/* seconds of wall time for n steps of a plain C loop over spr_step (the benchmark's reference) */
static double sprpy_time_c_loop(const sprModel* m, sprData* d, long n) {
  const double a = sprpy_now();
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) return -1;
  return sprpy_now() - a;
}
"""
CDEF_EXTRA = """
#define SPRPY_BUSY ...
int sprpy_acquire(unsigned long* flag);
void sprpy_release(unsigned long* flag);
void sprpy_release_mine(unsigned long* flag);
long sprpy_step_for(const sprModel* m, sprData* d, long n, double seconds, unsigned long* flag);
extern "Python" int sprpy_py_poll(void);
int sprpy_poll_hook(const sprModel* m, sprData* d, void* user);
double sprpy_time_c_loop(const sprModel* m, sprData* d, long n);
"""


def find_header(name, include_dirs):
    for d in include_dirs:
        if os.path.exists(os.path.join(d, name)):
            return os.path.join(d, name)
    raise SystemExit("build_ffi: %s not found in %s" % (name, include_dirs))


def cdef_text(include_dirs, cc=None):
    """the declarations of HEADERS, preprocessed with an empty <stddef.h> (CFFI knows size_t)"""
    cc = cc or os.environ.get("CC") or shutil.which("cc") or "gcc"
    with tempfile.TemporaryDirectory() as tmp:
        fake = os.path.join(tmp, "sys")
        os.makedirs(fake)
        open(os.path.join(fake, "stddef.h"), "w").close()
        top = os.path.join(tmp, "all.h")
        with open(top, "w") as f:
            for h in HEADERS:
                f.write('#include "%s"\n' % h)
        args = [cc, "-E", "-P", "-nostdinc", "-DSPR_DECLARATIONS_ONLY", "-I", fake] + sum((["-I", d] for d in include_dirs), []) + [top]
        text = subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True).stdout
    # integer constants the API names (SPR_NONE, SPR_PLUGIN_ABI, array bounds, ...)
    consts = {}
    for h in HEADERS:
        src = open(find_header(h, include_dirs)).read()
        for name, value in re.findall(r"^#define (SPR_\w+|SPRUNG_VERSION_\w+|SPRUNG_SOVERSION)\s+(\(?-?\d+\)?)\s*(?:/[/*].*)?$",
                                      src, re.M):
            consts[name] = value.strip("()")
    for inc in ("sprung/base.h", "sprung/version.h", "sprung/plugin.h", "sprung/model.h", "sprung/spec.h",
                "sprung/contact.h", "sprung/urdf.h", "sprung/analysis/drop.h"):
        try:
            src = open(find_header(inc, include_dirs)).read()
        except SystemExit:
            continue
        for name, value in re.findall(r"^#define (SPR_\w+|SPRUNG_VERSION_\w+|SPRUNG_SOVERSION)\s+(\(?-?\d+\)?)\s*(?:/[/*].*)?$",
                                      src, re.M):
            consts[name] = value.strip("()")
    text = "\n".join("#define %s %s" % kv for kv in sorted(consts.items())) + "\n" + text
    return text + CDEF_EXTRA


def make_ffi(include_dirs, library_dirs, rpath=None, **extension):
    include_dirs = [os.path.abspath(d) for d in include_dirs]
    library_dirs = [os.path.abspath(d) for d in library_dirs]
    ffi = cffi.FFI()
    ffi.cdef(cdef_text(include_dirs))
    includes = "".join('#include "%s"\n' % h for h in HEADERS)
    link = []
    if rpath:
        link = ["-Wl,-rpath," + r for r in rpath]
    ffi.set_source("sprung._sprung", "#define _DEFAULT_SOURCE 1\n" + includes + SOURCE_EXTRA,
                   include_dirs=list(include_dirs), library_dirs=list(library_dirs),
                   libraries=["sprung_models", "sprung", "m"], extra_link_args=link,
                   extra_compile_args=["-O2", "-Wno-unused-function"], **extension)
    return ffi


def find_sprung():
    """The include and library folders of a sprung to build against: SPRUNG_PREFIX (an install
    prefix or a CMake build tree), else pkg-config's sprung_models (PKG_CONFIG_PATH)."""
    prefix = os.environ.get("SPRUNG_PREFIX")
    if prefix:
        prefix = os.path.abspath(prefix)
        cache = os.path.join(prefix, "CMakeCache.txt")
        if os.path.exists(cache):  # a build tree: the source's headers, the generated version.h, build/lib
            src = re.search(r"^CMAKE_HOME_DIRECTORY:INTERNAL=(.*)$", open(cache).read(), re.M).group(1)
            return [os.path.join(src, "include"), os.path.join(prefix, "include")], [os.path.join(prefix, "lib")]
        libs = [os.path.join(prefix, d) for d in ["lib", "lib64"] + sorted(os.listdir(os.path.join(prefix, "lib")))
                if os.path.exists(os.path.join(prefix, d, "libsprung.so"))] if os.path.isdir(prefix) else []
        if not libs:
            raise SystemExit("sprung: SPRUNG_PREFIX=%s holds no lib*/libsprung.so (an install prefix or a build tree)"
                             % prefix)
        return [os.path.join(prefix, "include")], libs[:1]
    try:
        run = lambda *a: subprocess.run(["pkg-config"] + list(a) + ["sprung_models"], check=True,  # noqa: E731
                                        capture_output=True, text=True).stdout
        cflags, libs = run("--cflags-only-I"), run("--libs-only-L")
    except (OSError, subprocess.CalledProcessError):
        raise SystemExit("sprung: cannot find an installed sprung: set SPRUNG_PREFIX=<prefix or build tree>, or "
                         "PKG_CONFIG_PATH=<prefix>/lib/pkgconfig (cmake --install puts sprung_models.pc there)")
    return [f[2:] for f in shlex.split(cflags)], [f[2:] for f in shlex.split(libs)]


def ffi_for_setup():
    """setup.py's cffi_modules entry: the module for the interpreter that runs the build (its own
    ABI tag, not the stable ABI), with the libraries' folder as its run path."""
    inc, lib = find_sprung()
    return make_ffi(inc, lib, rpath=lib, py_limited_api=False)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--include", action="append", required=True)
    ap.add_argument("--libdir", action="append", required=True)
    ap.add_argument("--out", required=True, help="folder that receives sprung/_sprung*.so")
    ap.add_argument("--rpath", action="append", help="run-time search path for libsprung (may be $ORIGIN/...)")
    a = ap.parse_args()
    ffi = make_ffi(a.include, a.libdir, a.rpath)
    with tempfile.TemporaryDirectory() as tmp:
        so = ffi.compile(tmpdir=tmp, verbose=False)
        dest = os.path.join(a.out, "sprung")
        os.makedirs(dest, exist_ok=True)
        for old in os.listdir(dest):
            if old.startswith("_sprung") and old.endswith(".so"):
                os.remove(os.path.join(dest, old))
        shutil.copy(so, dest)
    print("build_ffi: %s" % os.path.join(dest, os.path.basename(so)))


if __name__ == "__main__":
    sys.exit(main())
