#!/usr/bin/env bash
# Mutation testing with cosmic-ray, one module at a time against its fast targeted tests.
#   pip install -e ".[mutation]"
#   bash mutation/run.sh scoring      (or any mutation/NAME.toml: operators, plan, runtimes,
#                                    arso, store, objective, steppers, simulation, compiled,
#                                    reference, evaluate, realtime, symbolic, validate,
#                                    trajectory, naive, kernel_source, digest, memo,
#                                    lazy_jit, kernel_cache)
#   bash mutation/run.sh scoring 2    (two mutants at a time, one loopback worker per core)
# cosmic-ray rewrites the module in place, so the mutants are made in a scratch copy of the
# tracked files (imported first through PYTHONPATH), never in the working tree; each worker
# has a copy of its own. The session, mutation/NAME.sqlite, is kept: running the command
# again finishes an interrupted one. Each mutant has the config's timeout; prints the
# survivors.
set -euo pipefail
name=${1:?usage: bash mutation/run.sh NAME [WORKERS], NAME one of mutation/*.toml}
workers=${2:-1}
[[ $workers =~ ^[1-9][0-9]*$ ]] || { echo "run.sh: WORKERS must be a whole number >= 1, not '$workers'" >&2; exit 2; }
[ -f "$(git rev-parse --show-toplevel)/mutation/$name.toml" ] || { echo "run.sh: no mutation/$name.toml" >&2; exit 2; }
repo=$(git rev-parse --show-toplevel)
session=$repo/mutation/$name.sqlite
scratch=$(mktemp -d)
pids=()
trap '[ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2>/dev/null; rm -rf "$scratch"' EXIT
copy() { mkdir -p "$1"; git -C "$repo" ls-files -co --exclude-standard -z | (cd "$repo" && xargs -0 cp -P --parents -t "$1"); }
copy "$scratch/main"
cd "$scratch/main"
export PYTHONPATH=$scratch/main
# Every test a config names runs, slow ones too (the ini options leave them out by default).
export PYTEST_ADDOPTS="-m ''"
[ -f "$session" ] || { cosmic-ray init "mutation/$name.toml" "$session"
                       cr-filter-operators "$session" "mutation/$name.toml"; }
config=mutation/$name.toml
if [ "$workers" -gt 1 ]; then
    urls=()
    for i in $(seq "$workers"); do
        port=$(python -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
        copy "$scratch/w$i"
        (cd "$scratch/w$i" && PYTHONPATH=$scratch/w$i exec python mutation/worker.py "$port") &
        pids+=($!)
        urls+=("\"http://127.0.0.1:$port\"")
        until python -c 'import socket, sys; socket.create_connection(("127.0.0.1", int(sys.argv[1])))' "$port" 2>/dev/null; do
            kill -0 "${pids[-1]}" 2>/dev/null || { echo "run.sh: worker $i did not start" >&2; exit 1; }
            sleep 0.2
        done
    done
    config=$scratch/http.toml
    python - "mutation/$name.toml" "$(IFS=,; echo "${urls[*]}")" > "$config" <<'PY'
import sys
text = open(sys.argv[1]).read()
local = '[cosmic-ray.distributor]\nname = "local"\n'
assert local in text, "the config's distributor is not local"
print(text.replace(local, '[cosmic-ray.distributor]\nname = "http"\n\n'
                   f'[cosmic-ray.distributor.http]\nworker-urls = [{sys.argv[2]}]\n'))
PY
fi
cosmic-ray exec "$config" "$session"
cr-report --show-pending "$session" | tail -n 3
cr-report "$session" | grep -B2 -A14 "SURVIVED" || true
