"""setup.py - builds the ptsim package's C extension against an installed or built libptsim.

Where the library is found, in this order:
  1. PTSIM_BUILD_DIR=/path/to/build: a CMake build tree of this repository (headers from the
     repository's include/, libraries from the build folder, which is also the run-time path);
  2. pkg-config ptsim (after `make install`; PKG_CONFIG_PATH for a non-standard prefix);
  3. ../include and ../build next to this folder (a build tree made by `make build`).
docs/python.md has the install commands (pip, and the offline forms)."""
import os
import shlex
import subprocess

import numpy
from setuptools import Extension, setup

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def from_build(build):
    build = os.path.abspath(build)
    src = REPO
    try:  # the source tree the build was configured from (this folder may be a copy elsewhere)
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith("CMAKE_HOME_DIRECTORY:INTERNAL="):
                    src = line.split("=", 1)[1].strip()
    except OSError:
        pass
    return {"include_dirs": [os.path.join(src, "include")], "library_dirs": [build], "runtime_library_dirs": [build]}


def from_pkg_config():
    try:
        cflags = subprocess.run(["pkg-config", "--cflags", "ptsim"], capture_output=True, text=True, check=True).stdout
        libs = subprocess.run(["pkg-config", "--libs-only-L", "ptsim"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    inc = [f[2:] for f in shlex.split(cflags) if f.startswith("-I")]
    lib = [f[2:] for f in shlex.split(libs) if f.startswith("-L")]
    return {"include_dirs": inc, "library_dirs": lib, "runtime_library_dirs": lib}


def locate():
    if os.environ.get("PTSIM_BUILD_DIR"):
        return from_build(os.environ["PTSIM_BUILD_DIR"])
    found = from_pkg_config()
    if found is not None:
        return found
    build = os.path.join(REPO, "build")
    if os.path.exists(os.path.join(build, "libptsim_io.so")):
        return from_build(build)
    raise SystemExit("ptsim: libptsim not found: set PTSIM_BUILD_DIR to a build folder, or install the "
                     "library (make install) so that pkg-config finds ptsim")


where = locate()
ext = Extension(
    "ptsim._ptsim",
    sources=["ptsim/_ptsim.c"],
    include_dirs=where["include_dirs"] + [numpy.get_include()],
    library_dirs=where["library_dirs"],
    runtime_library_dirs=where["runtime_library_dirs"],
    libraries=["ptsim_io", "ptsim_core"],
    extra_compile_args=["-std=c17", "-ffp-contract=off"],
)

setup(
    name="ptsim",
    version="0.1.0",
    description="Vehicle powertrain simulation (the ptsim C library) from Python",
    packages=["ptsim"],
    ext_modules=[ext],
    install_requires=["numpy"],
    python_requires=">=3.8",
)
