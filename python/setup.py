"""`pip install ./python`: builds the CFFI module against an installed sprung, found with
pkg-config (set PKG_CONFIG_PATH=<prefix>/lib/pkgconfig) or SPRUNG_PREFIX=<prefix>. No network:
Debian's setuptools, cffi and numpy are all it needs (pip install --no-build-isolation ./python)."""
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

from setuptools import setup
from setuptools.command.build_py import build_py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import build_ffi  # noqa: E402


def _dirs():
    prefix = os.environ.get("SPRUNG_PREFIX")
    if prefix:
        inc = [os.path.join(prefix, "include")]
        lib = [os.path.join(prefix, d) for d in ("lib", "lib64", "lib/x86_64-linux-gnu") if os.path.isdir(os.path.join(prefix, d))]
        return inc, lib
    try:
        cflags = subprocess.run(["pkg-config", "--cflags-only-I", "sprung_models"], check=True, capture_output=True,
                                text=True).stdout
        libs = subprocess.run(["pkg-config", "--libs-only-L", "sprung_models"], check=True, capture_output=True,
                              text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        raise SystemExit("sprung's setup.py: cannot find an installed sprung: set SPRUNG_PREFIX or PKG_CONFIG_PATH "
                         "(cmake --install puts sprung_models.pc in <prefix>/lib/pkgconfig)")
    return [f[2:] for f in shlex.split(cflags)], [f[2:] for f in shlex.split(libs)]


class BuildPy(build_py):
    def run(self):
        super().run()
        inc, lib = _dirs()
        ffi = build_ffi.make_ffi(inc, lib, rpath=lib)
        out = os.path.join(self.build_lib, "sprung")
        os.makedirs(out, exist_ok=True)
        tmp = tempfile.mkdtemp()
        try:
            so = ffi.compile(tmpdir=tmp, verbose=False)
            shutil.copy(so, out)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


setup(name="sprung", version="0.2.0", description="simulation of legged robots with compliant actuation",
      packages=["sprung"], cmdclass={"build_py": BuildPy}, python_requires=">=3.9", install_requires=["numpy", "cffi"])
