"""Counting checks for the Python test scripts: each check passes or prints
why it failed; finish() prints the counts and gives the exit status.
check(name, ok, detail) for suites of named cases; expect(ok, what) for
scripts that describe each failure in one message."""


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print(f"FAIL {name}: {detail}")

    def expect(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL:", what)

    def finish(self):
        print(f"{self.passed} passed, {self.failed} failed")
        return 0 if self.failed == 0 else 1
