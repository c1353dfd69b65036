#!/usr/bin/env bash
# Run the .clp workloads in benches/workloads/ through clipsx and through CLIPS 6.4
# (clips-ref, i.e. clipspy) side by side; print time and peak-memory ratios.
#
# usage: benches/compare.sh [WORKLOAD ...]     (names like manners-32, or .clp paths;
#                                              default: every benches/workloads/*.clp)
#
# environment:
#   CARGO_TARGET_DIR  where cargo builds clipsx (default: <repo>/target)
#   CLIPS_REF         the CLIPS 6.4 runner (default: /work/shared/tools/clips-ref)
#   RUNS              runs per program and workload; the best wall time is kept (default 3)
#   SLOW              a program whose first run takes longer than this many seconds is not
#                     run again (default 60)
#   TIMEOUT           seconds before a run is killed and reported as a timeout (default 1200)
#   NO_BUILD=1        skip the cargo build
#   KEEP=DIR          keep every run's output in DIR (default: a temporary directory, removed)
set -u

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
target=${CARGO_TARGET_DIR:-$root/target}
clips_ref=${CLIPS_REF:-/work/shared/tools/clips-ref}
runs=${RUNS:-3}
slow=${SLOW:-60}
timeout_s=${TIMEOUT:-1200}
clipsx=$target/release/clipsx

if [ -z "${NO_BUILD:-}" ]; then
    echo "building clipsx (release) into $target ..." >&2
    CARGO_TARGET_DIR=$target cargo build --release --quiet \
        --manifest-path "$root/Cargo.toml" --bin clipsx || exit 1
fi
[ -x "$clipsx" ] || { echo "no clipsx binary at $clipsx" >&2; exit 1; }
[ -x "$clips_ref" ] || command -v "$clips_ref" >/dev/null ||
    { echo "no CLIPS runner at $clips_ref" >&2; exit 1; }

if [ -n "${KEEP:-}" ]; then
    out=$KEEP; mkdir -p "$out"
else
    out=$(mktemp -d "${TMPDIR:-/tmp}/clipsx-bench.XXXXXX")
    trap 'rm -rf "$out"' EXIT
fi

# Peak RSS: GNU time if present, else a Python wrapper that polls the process's VmHWM.
# (getrusage is no use from Python: a child's peak RSS counts the Python pages it had
# until exec.) The poll runs every 5 ms, so growth in a run's last moments can be missed.
if [ -x /usr/bin/time ] && /usr/bin/time -v true >/dev/null 2>&1; then
    rss_tool=gnu-time
else
    rss_tool="python (VmHWM polling)"
    cat > "$out/rss.py" <<'EOF'
# rss.py STATS TIMEOUT CMD...: run CMD (stdout+stderr to STATS.stdout), write its peak RSS
# to STATS; exit with CMD's status, or 124 if it ran longer than TIMEOUT seconds.
import subprocess, sys, time
stats, limit, cmd = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
out = open(stats + ".stdout", "wb")
proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
def hwm():
    try:
        with open("/proc/%d/status" % proc.pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0
peak, deadline = 0, time.monotonic() + limit
while True:
    peak = max(peak, hwm())
    rc = proc.poll()
    if rc is not None:
        break
    if time.monotonic() > deadline:
        proc.kill(); proc.wait(); rc = 124
        break
    time.sleep(0.005)
with open(stats, "w") as f:
    f.write("Maximum resident set size (kbytes): %d\n" % peak)
sys.exit(rc)
EOF
fi

# run_once OUTFILE CMD... : sets T (wall seconds), K (peak RSS KiB), RC (exit status)
run_once() {
    local outfile=$1; shift
    local stats=$out/stats.$$ start end
    start=$EPOCHREALTIME
    if [ "$rss_tool" = gnu-time ]; then
        /usr/bin/time -v -o "$stats" timeout "$timeout_s" "$@" >"$outfile" 2>&1
        RC=$?
    else
        python3 "$out/rss.py" "$stats" "$timeout_s" "$@"
        RC=$?
        mv "$stats.stdout" "$outfile" 2>/dev/null
    fi
    end=$EPOCHREALTIME
    T=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')
    K=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$stats" 2>/dev/null)
    K=${K:-0}
    rm -f "$stats"
}

# measure TAG CMD... : best wall time over RUNS into BEST_T, max peak RSS into BEST_K,
# first run's output kept in $out/TAG.out and its exit status in FIRST_RC;
# BEST_T=timeout if a run was killed.
measure() {
    local tag=$1; shift
    local i
    BEST_T=""; BEST_K=0; FIRST_RC=0
    for ((i = 1; i <= runs; i++)); do
        run_once "$out/$tag.run$i" "$@"
        [ $i = 1 ] && { cp "$out/$tag.run1" "$out/$tag.out"; FIRST_RC=$RC; }
        if [ "$RC" = 124 ] || [ "$RC" = 137 ]; then BEST_T=timeout; BEST_K=$K; return; fi
        if [ -z "$BEST_T" ] || awk -v a="$T" -v b="$BEST_T" 'BEGIN { exit !(a < b) }'; then
            BEST_T=$T
        fi
        [ "$K" -gt "$BEST_K" ] && BEST_K=$K
        awk -v a="$T" -v s="$slow" 'BEGIN { exit !(a > s) }' && break
    done
}

mib() { awk -v k="$1" 'BEGIN { printf "%.1f", k / 1024 }'; }
# ratio A B: A/B with 2 significant-ish digits, "-" when not computable
ratio() {
    awk -v a="$1" -v b="$2" -v t="$timeout_s" 'BEGIN {
        p = ""; if (a == "timeout") { a = t; p = ">" }
        if (b + 0 <= 0.0005) { print "-"; exit }
        r = a / b; if (r >= 100) printf "%s%.0f", p, r; else if (r >= 10) printf "%s%.1f", p, r; else printf "%s%.2f", p, r }'
}
minus() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "timeout") print "timeout"; else { d = a - b; if (d < 0) d = 0; printf "%.3f", d } }'; }
minusm() { awk -v a="$1" -v b="$2" 'BEGIN { d = (a - b) / 1024; if (d < 0) d = 0; printf "%.1f", d }'; }

workloads=()
if [ $# -gt 0 ]; then
    for w in "$@"; do
        case $w in
            */*|*.clp) workloads+=("$w") ;;
            *) workloads+=("$here/workloads/$w.clp") ;;
        esac
    done
else
    for w in manners-16 manners-32 manners-64 manners-128 waltz-like join-fanout churn; do
        [ -f "$here/workloads/$w.clp" ] && workloads+=("$here/workloads/$w.clp")
    done
    for f in "$here"/workloads/*.clp; do
        case " ${workloads[*]} " in *" $f "*) ;; *) workloads+=("$f") ;; esac
    done
fi

# Startup baselines: an (exit)-only batch file. clips-ref is Python + clipspy + CLIPS.
printf '(exit)\n' > "$out/exit.clp"
measure base-clipsx "$clipsx" -f2 "$out/exit.clp"
bx_t=$BEST_T; bx_k=$BEST_K
measure base-clips "$clips_ref" "$out/exit.clp"
bc_t=$BEST_T; bc_k=$BEST_K

echo
echo "machine: $(nproc) cores, $(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null); load average before the runs: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD -- 2>/dev/null || rev="$rev + uncommitted changes"
echo "clipsx: $clipsx (built from $rev)"
echo "CLIPS:  $clips_ref ($(python3 -c 'import clips, importlib.metadata as m; print("clipspy", m.version("clipspy"))' 2>/dev/null || echo "clipspy"))"
echo "runs per program: $runs (best wall time; not repeated after a run over ${slow} s; timeout ${timeout_s} s); peak RSS via $rss_tool"
echo "startup baseline ((exit) only): clipsx $bx_t s $(mib "$bx_k") MiB; CLIPS (clips-ref) $bc_t s $(mib "$bc_k") MiB"
echo
echo "Raw (whole process, including CLIPS's Python start-up):"
echo
echo "| workload | clipsx s | CLIPS s | time clipsx/CLIPS | clipsx MiB | CLIPS MiB | mem clipsx/CLIPS | same output |"
echo "|---|---:|---:|---:|---:|---:|---:|:---:|"
net_rows=()
mismatch=()
for f in "${workloads[@]}"; do
    name=$(basename "$f" .clp)
    measure "$name.clipsx" "$clipsx" -f2 "$f"
    x_t=$BEST_T; x_k=$BEST_K; x_rc=$FIRST_RC
    measure "$name.clips" "$clips_ref" "$f"
    c_t=$BEST_T; c_k=$BEST_K; c_rc=$FIRST_RC
    if [ "$x_t" = timeout ] || [ "$c_t" = timeout ]; then
        same="n/a (timeout)"
    elif cmp -s "$out/$name.clipsx.out" "$out/$name.clips.out"; then
        same=yes
    else
        same=no; mismatch+=("$name")
    fi
    [ "$x_t" != timeout ] && [ "$x_rc" != 0 ] && same="$same (clipsx exit $x_rc)"
    [ "$c_t" != timeout ] && [ "$c_rc" != 0 ] && same="$same (CLIPS exit $c_rc)"
    xt_show=$x_t; [ "$x_t" = timeout ] && xt_show=">$timeout_s"
    echo "| $name | $xt_show | $c_t | $(ratio "$x_t" "$c_t") | $(mib "$x_k") | $(mib "$c_k") | $(ratio "$x_k" "$c_k") | $same |"
    xn_t=$(minus "$x_t" "$bx_t"); cn_t=$(minus "$c_t" "$bc_t")
    xn_show=$xn_t; [ "$xn_t" = timeout ] && xn_show=">$timeout_s"
    net_rows+=("| $name | $xn_show | $cn_t | $(ratio "$xn_t" "$cn_t") | $(minusm "$x_k" "$bx_k") | $(minusm "$c_k" "$bc_k") | $(ratio "$(minusm "$x_k" "$bx_k")" "$(minusm "$c_k" "$bc_k")") | $same |")
done
echo
echo "Start-up baseline subtracted (each engine's own (exit)-only run):"
echo
echo "| workload | clipsx s | CLIPS s | time clipsx/CLIPS | clipsx MiB | CLIPS MiB | mem clipsx/CLIPS | same output |"
echo "|---|---:|---:|---:|---:|---:|---:|:---:|"
for r in "${net_rows[@]}"; do echo "$r"; done

if [ ${#mismatch[@]} -gt 0 ]; then
    echo
    for name in "${mismatch[@]}"; do
        echo "== $name: output differs (< clipsx, > CLIPS)"
        diff "$out/$name.clipsx.out" "$out/$name.clips.out" | head -20
    done
    exit 2
fi
