"""clitest.py - what the CLI tests share: the tally (check(cond, what) counts and reports one
assertion, summary() prints the closing "N passed, N failed" line and returns the exit code), the
environment the binary runs in and one way to run it."""
import os
import subprocess


def test_env(src):
    """the environment with the project's LeakSanitizer suppressions (for the ASan build)"""
    env = dict(os.environ)
    if "suppressions=" not in env.get("LSAN_OPTIONS", ""):
        env["LSAN_OPTIONS"] = (env.get("LSAN_OPTIONS", "") + ":suppressions=" + os.path.join(src, "tests", "lsan.supp")
                               + ":print_suppressions=0").lstrip(":")
    return env


def run_ptsim(ptsim, env, *args, cwd=None):
    """(exit code, stdout, stderr) of one run of the binary"""
    r = subprocess.run([ptsim] + list(args), capture_output=True, text=True, cwd=cwd, timeout=300, env=env)
    return r.returncode, r.stdout, r.stderr


class Tally:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, cond, what):
        if cond:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL " + what)
        return cond

    def summary(self):
        print("%d passed, %d failed" % (self.passed, self.failed))
        return 1 if self.failed else 0
