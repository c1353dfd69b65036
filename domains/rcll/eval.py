#!/usr/bin/env python3
"""Plays the 25 RCLL benchmark games (benchmark-seeds.txt) with each selector and prints,
per selector, N, mean, median, stdev, min and max of the points, deliveries and late
deliveries, read from each game's final line
    [rcll] game over: points N deliveries D late L

    python3 domains/rcll/eval.py [--selectors central,random,rl] [--policy policies/rcll]
                                 [--clipsx PATH] [--seeds FILE] [--markdown]
                                 [-- EXTRA-FILES...]

Run from the repository root; EXTRA-FILES are loaded after domains/rcll.clp (options such
as domains/rcll/one-robot.clp)."""
import argparse, os, re, statistics, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
LINE = re.compile(r"^\[rcll\] game over: points (-?\d+) deliveries (\d+) late (\d+)$", re.M)

def play(clipsx, selector, seed, extra, policy):
    cmd = [clipsx, "run", "domains/rcll.clp", *extra, "--selector", selector, "--seed", str(seed)]
    if selector == "rl":
        cmd += ["--policy", policy]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    m = LINE.findall(out)
    if not m:
        sys.exit(f"no final line from {' '.join(cmd)}")
    return tuple(int(v) for v in m[-1])

def stats(values):
    return (len(values), statistics.mean(values), statistics.median(values),
            statistics.stdev(values) if len(values) > 1 else 0.0, min(values), max(values))

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--selectors", default="central,random")
    ap.add_argument("--clipsx", default=os.environ.get("CLIPSX", "target/release/clipsx"))
    ap.add_argument("--policy", default="policies/rcll")
    ap.add_argument("--seeds", default=os.path.join(HERE, "benchmark-seeds.txt"))
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("extra", nargs="*")
    args = ap.parse_args()
    seeds = [int(l) for l in open(args.seeds) if l.strip() and not l.startswith("#")]
    rows = []
    for sel in args.selectors.split(","):
        t0 = time.time()
        games = [play(args.clipsx, sel, s, args.extra, args.policy) for s in seeds]
        wall = (time.time() - t0) / len(seeds)
        for i, metric in enumerate(("points", "deliveries", "late")):
            rows.append((sel, metric) + stats([g[i] for g in games]))
        print(f"# {sel}: {len(seeds)} games, {wall * 1000:.0f} ms per game (wall, incl. process start)",
              file=sys.stderr)
    if args.markdown:
        print("| selector | metric | N | mean | median | stdev | min | max |")
        print("|---|---|---|---|---|---|---|---|")
        for r in rows:
            print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.1f} | {r[4]:.1f} | {r[5]:.1f} | {r[6]} | {r[7]} |")
    else:
        print(f"{'selector':<10}{'metric':<12}{'N':>4}{'mean':>9}{'median':>9}{'stdev':>9}{'min':>6}{'max':>6}")
        for r in rows:
            print(f"{r[0]:<10}{r[1]:<12}{r[2]:>4}{r[3]:>9.1f}{r[4]:>9.1f}{r[5]:>9.1f}{r[6]:>6}{r[7]:>6}")

if __name__ == "__main__":
    main()
