#!/usr/bin/env bash
# Install everything and run the whole test suite: layer contracts, then pytest (under Xvfb).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
.venv/bin/lint-imports
.venv/bin/python -m pytest "$@"
