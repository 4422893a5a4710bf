"""``export-data``: a store's runs in the data formats of COCO (cocopp) and IOHprofiler."""
from __future__ import annotations

from ..harness.store import Store, StoreError
from . import parse
from .report import warnings_as_lines

NAME = "export-data"
HELP = ("write a store's runs as COCO data (.info, .dat, .tdat, read by cocopp) or as "
        "IOHprofiler data (JSON and .dat, read by IOHanalyzer and iohinspector)")
EXAMPLE = "python -m arso_bench export-data results --format coco --out results-coco"
FORMATS = ("coco", "ioh")


def add_arguments(parser):
    parser.add_argument("directory", type=parse.store, help="the store, as written by `run --out`")
    parser.add_argument("--format", required=True, choices=FORMATS,
                        help="coco: one folder per optimizer for cocopp; ioh: one folder per "
                             "optimizer for IOHanalyzer and iohinspector")
    parser.add_argument("--out", required=True, type=parse.directory_to_write,
                        help="directory to write into (created if needed)")


def run(args) -> int:
    try:
        with warnings_as_lines():
            store = Store(args.directory)
            # A store whose other files are foreign is refused, as report refuses it.
            for name in ("problems.json", "sweep.json"):
                store.read_json(name)
    except StoreError as exc:
        raise parse.UsageError(str(exc)) from None
    if args.format == "coco":
        from ..formats.coco import write_coco as write
    else:
        from ..formats.ioh import write_ioh as write
    try:
        done = write(store.records, store.traces, args.out)
    except OSError as exc:
        raise parse.UsageError(f"cannot write {args.out}: {exc.strerror}") from None
    print(f"{done['runs']} runs of {len(done['algorithms'])} optimizers on "
          f"{len(done['functions'])} functions written to {args.out} ({args.format})")
    for key in done.get("left_out", []):
        print(f"left out: {key}, which has no finite reference score")
    if args.format == "coco":
        print("cocopp: set cocopp.testbedsettings.GECCOBBOBTestbed.settings"
              "['reference_algorithm_filename'] = '' first (docs/formats.md)")
    return 0
