#!/usr/bin/env python3
"""Runs the official CLIPS 6.4 test suite (test_suite/ of the CLIPS distribution) against clipsx.

    tests/conformance/run.py SUITE_DIR [CLIPSX] [--only44] [--tests a,b,c] [--keep DIR] [--diff]

SUITE_DIR is a checkout of test_suite/ (never modified: every run works on a fresh copy).
CLIPSX defaults to target/debug/clipsx. Each NAME.tst runs in a fresh process, the way the
suite's own driver (testall.tst) runs it: testall's global settings first, then
(batch "NAME.tst"), under the console's batch-with-echo flag (-f). Every transcript the test
dribbles into Actual/X.out is compared line by line with Expected/X.out, as compline.clp
does. One line per test: name, PASS/PASS*/FAIL, differing line count; then the pass counts.

A few expected lines carry a note the CLIPS developers added by hand (`52109 ;; Reference
mem-used number`, `TRUE ; FALSE on unsupported systems`), which no CLIPS prints. Such a line
is also judged the way its note says (see `judge`); a test whose only differences are
annotated lines judged correct is PASS* (it fails the strict count, which is kept).

If clipsx wrote no Actual/X.out (no dribble-on yet), the transcript is cut from the console's
output instead: what follows the echoed (dribble-on "Actual//X.out") up to and including the
echoed (dribble-off), with dribble-on's own printed TRUE supplied. See README.md.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

# The tests that use no COOL, generic functions, modules or binary load
# (reference note clips-conformance.md, section 2.2).
ONLY44 = """attchtst attchtst2 attchtst4 basicfnx bigbug ceerr conres dfnxcmd dfnxexe dftmpfun
drtest01 drtest02 drtest03 drtest04 dynsal exists factsfun fctpcstr fctquery firstjoin fldval50
globlerr globltst incrrset iofnx jnftrght joinshre joinview lgclexe mathfnx mfvmatch multifnx
pataddtn predcfnx rfrshagn sfmfmix strngfnx tceplace templerr textpro tmpldflt tmplmslt utf8
v640fun""".split()

# Drivers, not tests (testall runs the others; bug a subset; memtest compares mem-used).
NOT_TESTS = {"testall", "bug", "memtest"}

DRIBBLE = re.compile(r'\(dribble-on\s+"Actual//([^"]+)"\)')
MISSING = re.compile(r"\n\[EXPRNPSR3\] Missing function declaration for 'dribble-on'\.\n")


def settings(suite):
    """testall.tst's global switches: the lines before its first (open ...)."""
    lines = []
    with open(os.path.join(suite, "testall.tst"), encoding="latin-1") as f:
        for line in f:
            if line.startswith("(open"):
                break
            lines.append(line)
    return "".join(lines)


def emulate_dribble(console, name):
    """The transcript of Actual/NAME as the console printed it (see the module docs)."""
    echo = f'(dribble-on "Actual//{name}")'
    start = console.find(echo)
    if start < 0:
        return None
    line_end = console.find("\n", start)
    head = console[start:line_end]
    rest = console[line_end + 1 :] if line_end >= 0 else ""
    m = MISSING.match(rest)
    if m:
        rest = rest[m.end() :]
    if head.startswith(echo + ")") or not head.startswith(echo):
        # Inside a (progn (dribble-on ...) ... (dribble-off)): up to the next prompt.
        end = rest.find("CLIPS> ")
        body = rest if end < 0 else rest[:end]
        return body.rsplit("\n", 2)[0] + "\n" if body.count("\n") >= 1 else body
    end = rest.find("CLIPS> (dribble-off)")
    if end < 0:
        return "TRUE\n" + rest
    return "TRUE\n" + rest[: end + len("CLIPS> (dribble-off)")] + "\n"


# Expected lines the CLIPS developers annotated by hand: `VALUE ;; NOTE` (or `VALUE ; NOTE`).
# No CLIPS prints the note, so such a line never matches exactly; it is judged the way its
# note says instead, and a test whose only differences are such lines passes as PASS*.
ANNOTATED = re.compile(r"^(?P<value>.*?\S)\s+;;?\s*(?P<note>\S.*)$")
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
POINTER = re.compile(r"<Pointer-C-[^>]*>")
NULL_POINTER = re.compile(r"<Pointer-C-(?:\(nil\)|0x0+|0+|NULL)>")


def shape(text):
    """The text with its pointers and numbers taken out, and those values in order."""
    values = []

    def take(m):
        values.append(m.group(0))
        return "\0"

    return NUMBER.sub(take, POINTER.sub(take, text)), values


def judge(expected, actual, state):
    """How an annotated expected line judges the actual line: None when the line carries
    no note this runner knows (it is compared strictly), else True or False. `state` keeps
    the actual values of the last "reference" line for "same as above" notes."""
    if expected.startswith("CLIPS> "):
        return None  # an echoed command: its comment is part of the input
    m = ANNOTATED.match(expected)
    if not m:
        return None
    value, note = m.group("value"), m.group("note").lower()
    (e_shape, e_values), (a_shape, a_values) = shape(value), shape(actual.rstrip())
    if "unsupported systems" in note:
        # The platform's answer is the text before the note.
        return actual.rstrip() == value
    if "null pointer" in note:
        pointers_null = all(NULL_POINTER.fullmatch(v) for v in a_values if v.startswith("<"))
        numbers_same = [v for v in e_values if not v.startswith("<")] == [
            v for v in a_values if not v.startswith("<")
        ]
        return e_shape == a_shape and pointers_null and numbers_same
    close = re.search(r"close to (-?[\d.]+)", note)
    if close:
        target = float(close.group(1))
        if e_shape != a_shape or len(a_values) != len(e_values):
            return False
        return all(
            a == e or (NUMBER.fullmatch(a) and abs(float(a) - target) <= 1e-6 * max(1.0, abs(target)))
            for e, a in zip(e_values, a_values)
        )
    if "same as" in note:
        return e_shape == a_shape and state.get("reference") == a_values
    if "reference" in note:
        state["reference"] = a_values
        return e_shape == a_shape
    if "different" in note:
        return e_shape == a_shape
    return None


def differing_lines(expected, actual):
    """compline.clp's count: differing line pairs, plus the surplus of the longer file; and
    the differing pairs whose expected line is annotated by hand, with their verdict."""
    e, a = expected.split("\n"), actual.split("\n")
    if e and e[-1] == "":
        e.pop()
    if a and a[-1] == "":
        a.pop()
    n = sum(1 for x, y in zip(e, a) if x != y)
    details, annotated, state = [], [], {}
    for i, (x, y) in enumerate(zip(e, a)):
        if x == y:
            continue
        verdict = judge(x, y, state)
        if verdict is None:
            details.append((i + 1, x, y))
        else:
            annotated.append((i + 1, x, y, verdict))
    return n + abs(len(e) - len(a)), details, annotated


def read(path):
    with open(path, encoding="latin-1") as f:
        return f.read()


def run_test(work, clipsx, name, setup, timeout):
    tst = os.path.join(work, name + ".tst")
    outputs = DRIBBLE.findall(read(tst))
    driver = os.path.join(work, f"Temp/run-{name}.clp")
    with open(driver, "w") as f:
        f.write(setup + f'(batch "{name}.tst")\n(exit)\n')
    for o in outputs:
        p = os.path.join(work, "Actual", o)
        if os.path.exists(p):
            os.remove(p)
    try:
        proc = subprocess.run(
            [clipsx, "-f", driver],
            cwd=work,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            timeout=timeout,
        )
        console = proc.stdout.decode("latin-1")
        status = None if proc.returncode >= 0 else f"signal {-proc.returncode}"
    except subprocess.TimeoutExpired as e:
        console = (e.stdout or b"").decode("latin-1")
        status = "timeout"
    with open(os.path.join(work, "Results", name + ".console"), "w", encoding="latin-1") as f:
        f.write(console)
    total, details, annotated = 0, [], []
    for o in outputs:
        expected_path = os.path.join(work, "Expected", o)
        if not os.path.exists(expected_path):
            continue
        expected = read(expected_path)
        actual_path = os.path.join(work, "Actual", o)
        if os.path.exists(actual_path):
            actual = read(actual_path)
        else:
            actual = emulate_dribble(console, o) or ""
            with open(actual_path, "w", encoding="latin-1") as f:
                f.write(actual)
        n, d, ann = differing_lines(expected, actual)
        total += n
        details.extend((o,) + x for x in d)
        annotated.extend((o,) + x for x in ann)
    return total, status, details, annotated


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("suite", help="the test_suite/ directory")
    ap.add_argument("clipsx", nargs="?", default=os.path.join(os.path.dirname(__file__), "../../target/debug/clipsx"))
    ap.add_argument("--only44", action="store_true", help="run only the 44 COOL/module/generic-free tests")
    ap.add_argument("--tests", help="comma-separated test names")
    ap.add_argument("--keep", help="work in this directory (kept) instead of a temporary copy")
    ap.add_argument("--diff", action="store_true", help="show the first differing lines of each failure")
    ap.add_argument("--timeout", type=float, default=60)
    args = ap.parse_args()
    suite = os.path.abspath(args.suite)
    clipsx = os.path.abspath(args.clipsx)
    if not os.path.exists(os.path.join(suite, "testall.tst")):
        sys.exit(f"{suite}: not a CLIPS test_suite directory (no testall.tst)")
    if args.tests:
        names = args.tests.split(",")
    elif args.only44:
        names = ONLY44
    else:
        names = sorted(f[:-4] for f in os.listdir(suite) if f.endswith(".tst") and f[:-4] not in NOT_TESTS)
    work = os.path.abspath(args.keep) if args.keep else tempfile.mkdtemp(prefix="clips-suite-")
    if os.path.exists(work):
        shutil.rmtree(work)
    shutil.copytree(suite, work)
    for d in ("Actual", "Results", "Temp"):
        os.makedirs(os.path.join(work, d), exist_ok=True)
    setup = settings(work)
    passed = passed_judged = 0
    for name in names:
        n, status, details, annotated = run_test(work, clipsx, name, setup, args.timeout)
        ok = n == 0 and status is None
        # Every difference is on an annotated line, judged as its note says.
        unjudged = n - sum(1 for *_, verdict in annotated if verdict)
        ok_judged = ok or (status is None and n > 0 and unjudged == 0)
        passed += ok
        passed_judged += ok_judged
        extra = f" ({status})" if status else ""
        result = "PASS" if ok else "PASS*" if ok_judged else "FAIL"
        notes = f" [{len(annotated)} annotated, {unjudged} after judging]" if annotated else ""
        print(f"{name:<10} {result:<5} {n}{notes}{extra}", flush=True)
        if args.diff and not ok:
            for o, i, e, a, verdict in annotated:
                mark = "ok" if verdict else "NOT OK"
                print(f"    {o}:{i} annotated ({mark})\n      expected: {e}\n      actual:   {a}")
            for o, i, e, a in details[:6]:
                print(f"    {o}:{i}\n      expected: {e}\n      actual:   {a}")
    print(f"passed {passed} of {len(names)} strictly; {passed_judged} of {len(names)} "
          f"with annotated lines judged (PASS*)")
    if not args.keep:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
