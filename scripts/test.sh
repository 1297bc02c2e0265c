#!/usr/bin/env bash
# Builds popup90 and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bash scripts/make_targets.sh
shared=${POPUP90_SHARED:-../shared}
[ -f "$shared/data/reference/bunny_layout.txt" ] ||
  echo "note: the prototype's reference data is not at $shared/data/reference: reference tests will be SKIPPED"
ctest --test-dir build -j "$(nproc)" --output-on-failure --no-tests=error
