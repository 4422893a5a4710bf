#!/usr/bin/env bash
# Mutation testing with cosmic-ray, one module at a time against its fast targeted tests.
#   pip install -e ".[mutation]"
#   bash mutation/run.sh index      (or any mutation/NAME.toml: operators, plan, stats,
#                                    arso, store, objective, steppers, simulation, compiled,
#                                    reference, evaluate, realtime, symbolic, validate,
#                                    trajectory, naive, kernel_source, digest, memo,
#                                    lazy_jit, kernel_cache)
# cosmic-ray rewrites the module in place, so the mutants are made in a scratch copy of the
# tracked files (imported first through PYTHONPATH), never in the working tree. The session,
# mutation/NAME.sqlite, is kept: running the command again finishes an interrupted one.
# Serial, one mutant at a time, each with the config's timeout; prints the survivors.
set -euo pipefail
name=${1:?usage: bash mutation/run.sh NAME, one of mutation/*.toml}
[ -f "$(git rev-parse --show-toplevel)/mutation/$name.toml" ] || { echo "run.sh: no mutation/$name.toml" >&2; exit 2; }
repo=$(git rev-parse --show-toplevel)
session=$repo/mutation/$name.sqlite
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
git -C "$repo" ls-files -co --exclude-standard -z | (cd "$repo" && xargs -0 cp --parents -t "$scratch")
cd "$scratch"
export PYTHONPATH=$scratch
[ -f "$session" ] || { cosmic-ray init "mutation/$name.toml" "$session"
                       cr-filter-operators "$session" "mutation/$name.toml"; }
cosmic-ray exec "mutation/$name.toml" "$session"
cr-report --show-pending "$session" | tail -n 3
cr-report "$session" | grep -B2 -A14 "SURVIVED" || true
