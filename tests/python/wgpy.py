"""The Python tests' checks, summary and expected failures (as tests/wgtest.h).

Each test program imports this, calls check()/close()/skip(), and ends with
finish(): one line "N passed, M failed" (", K skipped"), exit 1 on a
failure. EXPECTED is a fixed list of names per program, written in its
source: a listed check that fails prints "expected failure: NAME: figure"
and is not counted as passed; a listed check that passes is a failure."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
B = os.environ.get("B", os.path.join(ROOT, "build"))
os.environ.setdefault("WEINGARTEN_LIB", os.path.join(B, "libweingarten.so"))
SHARED = os.environ.get("WG_SHARED", os.path.join(ROOT, "..", "shared"))
WG = os.environ.get("WGT_WG", os.path.join(B, "wg"))
# one scratch folder per Python variant: tests/run.sh runs programs side
# by side, and two variants' runs of one test must not share files
SCRATCH = os.path.join(B, "pytest", os.environ.get("WGT_VARIANT") or "default")
os.makedirs(SCRATCH, exist_ok=True)  # (Python 3.2+)

_counts = {"passed": 0, "failed": 0, "skipped": 0}
EXPECTED = set()
_seen_expected = set()


def check(name, ok, figure=""):
    """One check; figure says what was measured (printed on failure)."""
    if name in EXPECTED:
        _seen_expected.add(name)
        if ok:
            print("FAIL %s: listed as an expected failure but passed (%s): "
                  "take it off the list" % (name, figure))
            _counts["failed"] += 1
        else:
            print("expected failure: %s: %s" % (name, figure))
        return ok
    if ok:
        _counts["passed"] += 1
    else:
        _counts["failed"] += 1
        print("FAIL %s: %s" % (name, figure))
    return ok


def close(name, got, want, rel=1e-12, abs_tol=0.0):
    """|got - want| <= rel |want| + abs_tol."""
    ok = abs(got - want) <= rel * abs(want) + abs_tol
    return check(name, ok, "got %.17g, want %.17g (rel %.1e)" % (got, want, rel))


def raises(name, exc_type, fn, test=None):
    """fn() must raise exc_type; test(e) (if given) must hold."""
    try:
        fn()
    except exc_type as e:
        ok = test(e) if test else True
        return check(name, ok, "raised %r" % (e,))
    except Exception as e:  # the wrong exception is a failure, not a crash
        return check(name, False, "raised %s %r instead of %s" % (type(e).__name__, e,
                                                                 exc_type.__name__))
    return check(name, False, "did not raise %s" % exc_type.__name__)


def skip(name, reason):
    _counts["skipped"] += 1
    print("skip: %s: %s" % (name, reason))


def run_wg(*args):
    """The wg tool's standard output (the C side of a comparison)."""
    p = subprocess.run([WG] + list(args), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


def finish():
    for name in sorted(EXPECTED - _seen_expected):
        print("FAIL %s: listed as an expected failure but never checked" % name)
        _counts["failed"] += 1
    c = _counts
    line = "%d passed, %d failed" % (c["passed"], c["failed"])
    if c["skipped"]:
        line += ", %d skipped" % c["skipped"]
    print(line)
    sys.exit(1 if c["failed"] else 0)
