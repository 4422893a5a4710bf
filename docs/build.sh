#!/bin/sh
# Build the HTML documentation against the installed package, warnings as errors.
# From anywhere; needs the docs extra: pip install ".[docs]" (and the package itself).
set -eu
cd "$(dirname "$0")/.."
exec python -P -m sphinx -W --keep-going -b html docs docs/_build/html "$@"
