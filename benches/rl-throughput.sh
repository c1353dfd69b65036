#!/usr/bin/env bash
# Training throughput of `clipsx train --envs 2` (decisions per second, the whole trainer:
# episodes, observations, rollouts and PPO updates) on Blocksworld and RCLL, and, with
# CALLGRIND=1, the instructions per decision of one engine (callgrind counts instructions,
# not seconds, so the number holds on a machine shared with other work).
#
#   benches/rl-throughput.sh                 # both domains
#   STEPS=4096 benches/rl-throughput.sh rcll # one domain, more steps
#   CALLGRIND=1 benches/rl-throughput.sh     # also instructions per decision (slow)
#   NO_BUILD=1 ...                           # skip cargo build --release
#
# (rl-select-goal) latency and the PPO update alone: cargo bench --bench rl -- select update
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${CLIPSX:-target/release/clipsx}
[ -n "${NO_BUILD:-}" ] || cargo build --release -q
domains=("$@")
[ ${#domains[@]} -gt 0 ] || domains=(blocksworld rcll)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for d in "${domains[@]}"; do
  steps=${STEPS:-$([ "$d" = blocksworld ] && echo 512 || echo 4096)}
  line=$("$BIN" train "domains/$d.clp" --out "$out/$d" --envs 2 --steps "$steps" \
           --n-steps $((steps / 4)) --seed 1 --checkpoint-every 0 2>/dev/null | sed -n 1p)
  echo "$d: $line"
  if [ -n "${CALLGRIND:-}" ]; then
    n=$((steps / 8))
    valgrind --tool=callgrind --callgrind-out-file="$out/cg.$d" "$BIN" train "domains/$d.clp" \
      --out "$out/$d-cg" --envs 1 --steps "$n" --n-steps "$n" --epochs 1 --seed 1 \
      --checkpoint-every 0 >/dev/null 2>"$out/cg.$d.log"
    ir=$(grep -o 'refs: *[0-9,]*' "$out/cg.$d.log" | tr -dc '0-9')
    echo "$d: $ir instructions for $n decisions (one engine, load and one update included): $((ir / n)) per decision"
  fi
done
