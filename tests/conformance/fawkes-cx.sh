#!/usr/bin/env bash
# Loads the Fawkes CLIPS Executive's .clp files (src/plugins/clips-executive/clips/ of the
# public repository fawkesrobotics/fawkes, with the clips plugin's base files
# src/plugins/clips/clips/) into clipsx, with Fawkes's C++ host functions stubbed as
# deffunctions, and lists every function clipsx does not know. With CLIPS 6.4's runner
# (CLIPS_REF, default ../shared/tools/clips-ref) the same load runs through CLIPS and the
# names only clipsx misses are listed: those are gaps in clipsx's function library.
#
# usage: tests/conformance/fawkes-cx.sh FAWKES_CHECKOUT   (uses target/release/clipsx)
set -euo pipefail
fawkes=${1:?usage: $0 FAWKES_CHECKOUT}
root=$(cd "$(dirname "$0")/../.." && pwd)
clipsx=${CLIPSX:-$root/target/release/clipsx}
clips_ref=${CLIPS_REF:-$root/../shared/tools/clips-ref}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cp -r "$fawkes/src/plugins/clips-executive/clips/." "$work/"
mkdir -p "$work/base" && cp "$fawkes"/src/plugins/clips/clips/*.clp "$work/base/"

# Host functions the Fawkes plugins provide in C++ (bson, blackboard, robot memory, mutexes,
# skills, time, configuration, features).
host=(bson-create bson-get blackboard-create-msg blackboard-open-reading blackboard-get-info
  now now-systime skill-call map-action-skill config-load ff-feature-request
  rm-structured-fact-to-bson robmem-remove robmem-trigger-destroy wm-robmem-trigger-register
  robmem-mutex-create-async robmem-mutex-try-lock-async robmem-mutex-unlock-async
  robmem-mutex-renew-lock-async robmem-mutex-expire-locks-async
  mutex-register-trigger mutex-try-lock-async mutex-unlock-async mutex-flush-locks-async
  mutex-expire-locks-async blackboard-send-msg blackboard-set-msg-field bson-append
  bson-append-regex bson-append-time bson-destroy bson-get-time bson-has-field
  robmem-trigger-register robmem-upsert blackboard-close bson-append-array bson-get-array
  robmem-query robmem-cursor-next robmem-cursor-more robmem-cursor-destroy)
for f in "${host[@]}"; do
  echo "(deffunction $f (\$?args) \"Fawkes host function (stub)\" FALSE)"
done > "$work/stubs.clp"

cd "$work"
files=(base/utils.clp base/time.clp base/path.clp base/ff-config.clp base/blackboard.clp
  saliences.clp init.clp plan.clp goal.clp domain.clp worldmodel.clp cx-identity.clp
  wm-domain-sync.clp wm-config.clp skills.clp goal-tree.clp goals/*.clp resource-locks.clp
  lock-actions.clp coordination-mutex.clp pddl.clp pddl-init.clp execmon/*.clp
  action-selection/sequential.clp skills-actions.clp blackboard-init.clp
  wm-template-facts.clp robot-memory-sync.clp wm-robmem-sync.clp robmem-wait-init.clp)
{
  echo '(load "stubs.clp")'
  for f in "${files[@]}"; do if [ -f "$f" ]; then echo "(load \"$f\")"; fi; done
} > load.bat

missing() { grep -o "Missing function declaration for '[^']*'" | sed "s/.*for '\(.*\)'/\1/" | sort -u; }
"$clipsx" -f2 load.bat </dev/null 2>&1 | missing > clipsx.txt || true
echo "functions clipsx did not know while loading ${#files[@]} CLIPS Executive files: $(wc -l < clipsx.txt)"
sed 's/^/  /' clipsx.txt
if [ -x "$clips_ref" ]; then
  "$clips_ref" load.bat 2>&1 | missing > clips.txt || true
  echo "of these, known to CLIPS 6.4 (gaps in clipsx): $(comm -23 clipsx.txt clips.txt | wc -l)"
  comm -23 clipsx.txt clips.txt | sed 's/^/  /'
fi
