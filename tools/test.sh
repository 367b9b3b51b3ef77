#!/usr/bin/env bash
# Runs every test (GoogleTest and pytest, through ctest) after an idempotent set-up.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
