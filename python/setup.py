"""`pip install ./python`: the metadata is in pyproject.toml; this adds the CFFI extension
module (sprung._sprung), compiled by and for the interpreter that runs the build against an
installed sprung: SPRUNG_PREFIX=<prefix or build tree>, else pkg-config (PKG_CONFIG_PATH=
<prefix>/lib/pkgconfig). No network: python3 -m pip install --no-build-isolation ./python with
setuptools, wheel, cffi and numpy present (Debian: python3-setuptools python3-wheel python3-cffi
python3-numpy)."""
from setuptools import setup

setup(cffi_modules=["build_ffi.py:ffi_for_setup"])
