"""clitest.py - the tally the CLI tests share: check(cond, what) counts and reports one assertion,
summary() prints the closing "N passed, N failed" line and returns the exit code."""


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
