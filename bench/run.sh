#!/usr/bin/env bash
# One command: install what is missing, then run the benchmark. Arguments go to run.py
# (--quick for a few parts at the small size; see `bench/.venv/bin/python bench/run.py --help`).
set -euo pipefail
BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bash "$BENCH/setup.sh"
cd "$(dirname "$BENCH")"
exec "$BENCH/.venv/bin/python" "$BENCH/run.py" "$@"
