"""results.py - what the shell tests' Python checks share: a run's
results.json by name, the backends that started, and named checks that
keep going and count their failures.

    import sys; sys.path.insert(0, TESTS_DIR); from results import begin, load
    d, names, t = begin(out)  # "defaults": its results, the backends started (or a skip), the checks
    t.check(c["status"] == "PASS", "%s: %s" % (c["case"], c["status"]))
    t.finish("bump")          # prints the count; exits 1 when any check failed
"""
import json
import sys


def load(out, name):
    """OUT/NAME/results.json as parsed."""
    with open("%s/%s/results.json" % (out, name)) as f:
        return json.load(f)


def started(d):
    """The names of the backends that started in the results d."""
    return [b["name"] for b in d["backends"] if b["started"]]


def skip(why):
    """Exit 77 (ctest's skip code here) with the reason."""
    print("skip: " + why)
    sys.exit(77)


def begin(out, name="defaults"):
    """The run OUT/NAME's results, the backends that started in it (a skip
    when none did) and a fresh Checks: the start every shell test shares."""
    d = load(out, name)
    names = started(d)
    if not names:
        skip("no backend started")
    return d, names, Checks()


class Checks:
    def __init__(self):
        self.bad = []

    def check(self, ok, msg):
        print(("ok   " if ok else "FAIL ") + msg)
        if not ok:
            self.bad.append(msg)
        return ok

    def finish(self, what):
        print("%s: %d problems" % (what, len(self.bad)))
        sys.exit(1 if self.bad else 0)
