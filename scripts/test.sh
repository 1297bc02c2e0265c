#!/usr/bin/env bash
# Installs what the tests need (scripts/setup.sh: a no-op when present), builds popup90 and runs
# every test through ctest.
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   the same suite built with AddressSanitizer + UBSan in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
shared=${POPUP90_SHARED:-../shared}
[ -f "$shared/data/reference/bunny_layout.txt" ] ||
  echo "note: the prototype's reference data is not at $shared/data/reference: reference tests will be SKIPPED"
if [ "${1:-}" = "--sanitize" ]; then
  # -O1 -g1 (line tables): what the sanitizers recommend, and the CGAL translation units compile
  # in a quarter of RelWithDebInfo's time (native_engine.cpp: 182 s instead of ~700 s).
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DBUILD_TESTING=ON \
    -DPOPUP90_SANITIZE=ON >/dev/null
  cmake --build build-asan -j "$(nproc)"
  bash scripts/make_targets.sh
  # Leaks are errors too; the prepared design the CLI keeps until exit stays reachable.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # The fold check of every example (and of the bunny, torus and tower at other g_f), the
  # openscad/wasm agreement, the README tutorial, the Customizer grids, the (T, g_f) sweeps, the
  # 500-component design, the fine target, the comparison with the prototype's print, the
  # slicer, the golden files, byte-reproducibility and the repair of libcgal-demo's dirty meshes
  # (CGAL's autorefinement and alpha wrap: 82 s) run unsanitized above; under the sanitizers they
  # would take most of CI's time (the tutorial alone 318 s, 500 components 211 s, the prototype's
  # bunny 74 s) for code the other tests cover (verify.caught, verify.printability, unit.edit,
  # watch, render.*, targets.native, unit.target, the bad-input corpus, fuzz_layout).
  ctest --test-dir build-asan -j "$(nproc)" --output-on-failure --no-tests=error -LE long \
    -E "verify.examples|verify.narrow_gap|verify.deterministic|targets.engines|targets.repair|tutorial|customizer|sweep|limits.components|limits.fine_target|reference.prototype_bunny|outputs.slicer|golden|files.reproducible"
  exit
fi
bash scripts/build.sh
bash scripts/make_targets.sh
# The long tests (ctest -L long: openscad 2021.01 over every Customizer value, ~25 min) are run by hand.
ctest --test-dir build -j "$(nproc)" --output-on-failure --no-tests=error -LE long
