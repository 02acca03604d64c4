#!/usr/bin/env python3
"""make install: the installed library, headers, pkg-config file and CMake package let a C
program build and run (examples/road_load.c, both ways). Skipped in sanitizer builds, whose
libraries need the sanitizer runtime in every program that links them."""
import os, re, shutil, subprocess, sys, tempfile

ptsim = os.path.abspath(sys.argv[1])
build = os.path.dirname(ptsim)
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
passed = failed = 0

def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name} {detail}")

cache = open(os.path.join(build, "CMakeCache.txt")).read()
if re.search(r"^PTSIM_SANITIZE:BOOL=ON", cache, re.M):
    print("sanitizer build: install test skipped")
    print("0 passed, 0 failed")
    sys.exit(0)

tmp = tempfile.mkdtemp(prefix="ptsim-install-")
try:
    prefix = os.path.join(tmp, "prefix")
    r = subprocess.run(["cmake", "--install", build, "--prefix", prefix], capture_output=True, text=True)
    check("cmake --install", r.returncode == 0, r.stderr[-500:])
    libdir = next((os.path.join(prefix, d) for d in ("lib", "lib64", "lib/x86_64-linux-gnu") if os.path.isdir(os.path.join(prefix, d, "pkgconfig"))), None)
    check("pkgconfig dir", libdir is not None)
    for h in ("pt.h", "pt_status.h", "pt_table.h", "pt_vehicle.h", "pt_io.h"):
        check("header " + h, os.path.exists(os.path.join(prefix, "include", "pt", h)))
    vehicle = os.path.join(src, "data", "vehicles", "compact_gasoline.yaml")
    env = dict(os.environ, PKG_CONFIG_PATH=os.path.join(libdir, "pkgconfig"))
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "ptsim"], env=env, capture_output=True, text=True)
    check("pkg-config ptsim", flags.returncode == 0, flags.stderr)
    exe = os.path.join(tmp, "road_load_pc")
    # exactly the command of examples/README.md: no -rpath of our own, and the program runs
    # without LD_LIBRARY_PATH (ptsim.pc puts the run path of its libdir in Libs)
    r = subprocess.run(["cc", os.path.join(src, "examples", "road_load.c"), "-o", exe] + flags.stdout.split(),
                       capture_output=True, text=True)
    check("compile with pkg-config", r.returncode == 0, r.stderr[-800:])
    bare = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    if r.returncode == 0:
        out = subprocess.run([exe, vehicle], capture_output=True, text=True, env=bare)
        check("run pkg-config build without LD_LIBRARY_PATH", out.returncode == 0 and "Compact gasoline car" in out.stdout, out.stderr)
    exb = os.path.join(tmp, "cmake-example")
    r = subprocess.run(["cmake", "-S", os.path.join(src, "examples"), "-B", exb, f"-DCMAKE_PREFIX_PATH={prefix}"], capture_output=True, text=True)
    check("configure with find_package(ptsim)", r.returncode == 0, r.stderr[-800:])
    if r.returncode == 0:
        r = subprocess.run(["cmake", "--build", exb], capture_output=True, text=True)
        check("build with find_package(ptsim)", r.returncode == 0, r.stdout[-800:])
        out = subprocess.run([os.path.join(exb, "road_load"), vehicle], capture_output=True, text=True, env=bare)
        check("run find_package build without LD_LIBRARY_PATH", out.returncode == 0 and "power_kw" in out.stdout, out.stderr)
    out = subprocess.run([os.path.join(prefix, "bin", "ptsim"), "cycle", "stats", "udds", "--json"], capture_output=True, text=True,
                         env={k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"})
    check("installed ptsim runs with embedded cycles", out.returncode == 0 and "distance_km" in out.stdout, out.stderr)
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
