#!/usr/bin/env python3
"""Re-run every CLIPS-compatible golden program through real CLIPS 6.4 and compare.

Every `tests/programs/clips/**/<case>.clp` (files under `data/` folders are inputs, not
cases) is run by `../shared/tools/clips-ref` in the case's folder, exactly as
`tests/golden.rs` runs clipsx, and CLIPS's output must equal `<case>.out` byte for byte.
This guarantees that no expected output was produced by clipsx itself.

usage: tests/verify_with_clips.py [--clips-ref PATH]   (needs: pip install clipspy)
"""
import argparse
import os
import concurrent.futures
import difflib
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def cases():
    suite = ROOT / "tests" / "programs" / "clips"
    for path in sorted(suite.rglob("*.clp")):
        if "data" not in path.relative_to(suite).parts[:-1]:
            yield path


def clips_output(tool, case):
    result = subprocess.run(
        [sys.executable, str(tool), case.name],
        cwd=case.parent,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        timeout=60,
    )
    return result.stdout.decode("utf-8", "replace")


def check(tool, case):
    expected_path = case.with_suffix(".out")
    actual = clips_output(tool, case)
    if not expected_path.exists():
        return f"{case.relative_to(ROOT)}: no .out file (CLIPS prints {actual!r})"
    expected = expected_path.read_text(encoding="utf-8", errors="replace")
    if expected == actual:
        return None
    diff = difflib.unified_diff(
        expected.splitlines(True), actual.splitlines(True), "expected (.out)", "CLIPS 6.4"
    )
    return f"{case.relative_to(ROOT)}: .out differs from CLIPS 6.4\n" + "".join(diff)


def default_clips_ref():
    """$CLIPS_REF, else ../shared/tools/clips-ref beside the checkout, else /work/shared's."""
    if os.environ.get("CLIPS_REF"):
        return os.environ["CLIPS_REF"]
    beside = ROOT.parent / "shared" / "tools" / "clips-ref"
    if beside.exists():
        return str(beside)
    return "/work/shared/tools/clips-ref"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--clips-ref", default=default_clips_ref())
    args = parser.parse_args()
    tool = pathlib.Path(args.clips_ref)
    if not tool.exists():
        print(f"clips-ref not found at {tool}", file=sys.stderr)
        return 2
    all_cases = list(cases())
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        problems = [p for p in pool.map(lambda c: check(tool, c), all_cases) if p]
    for p in problems:
        print(p)
    failed = len(problems)
    print(f"clips-ref: {len(all_cases) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
