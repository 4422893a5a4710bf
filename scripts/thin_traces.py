"""Write a store's traces for keeping: compressed, without each point's J and lambdas.

The report, the statistics and ``export-data`` read a trace's evaluations, scores, seconds
and calls by kind only; a run's final J and lambdas are in its record. Each point's J and
lambdas are most of a trace's bytes (a run restarted until its budget keeps about a hundred
points), so the kept copy leaves them out. ``TRACES`` is the store's ``traces.jsonl``; the
output, ``traces.jsonl.gz`` or ``traces.jsonl.xz`` (by its suffix; xz packs tighter, for a
large store), is read by the store as it is. Both are written without a
time stamp, so the same traces give the same bytes.

    python scripts/thin_traces.py /tmp/store/traces.jsonl --out results/traces.jsonl.gz
"""
from __future__ import annotations

import argparse
import gzip
import json
import lzma
from pathlib import Path

DROPPED = ("J", "lambdas")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("traces", type=Path, help="a store's traces.jsonl")
    parser.add_argument("--out", type=Path, required=True,
                        help="the .jsonl.gz or .jsonl.xz to write")
    args = parser.parse_args()
    if args.out.suffix not in (".gz", ".xz"):
        parser.error(f"--out must end in .gz or .xz, got {args.out.name}")
    # gzip with mtime=0 (gzip -n); xz's format holds no time stamp.
    packed = (gzip.GzipFile(args.out, "wb", mtime=0) if args.out.suffix == ".gz"
              else lzma.open(args.out, "wb", preset=9 | lzma.PRESET_EXTREME))
    with args.traces.open() as src, packed as out:
        for line in src:
            trace = {k: v for k, v in json.loads(line).items() if k not in DROPPED}
            out.write((json.dumps(trace) + "\n").encode())


if __name__ == "__main__":
    main()
