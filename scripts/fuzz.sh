#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UBSan) in build-fuzz/ and runs each
# for SECONDS (default 600), two at a time, from seed corpora made of the examples and the
# bad-input corpus. Crashes land in build-fuzz/crashes/TARGET/; add each to tests/bad/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: design layout stl off profiles
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(design layout stl off profiles)
command -v clang++ >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang >/dev/null; }
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF \
  -DPOPUP90_FUZZ=ON -DPOPUP90_SANITIZE=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")
# Seeds of the shapes that once broke the JSON readers: nesting 100,000 deep, a 1 MB string,
# 2000 components (over the limit of 1000).
mkdir -p build-fuzz/seeds
{ printf '{"format": "popup90/1", "base": {"width": '; head -c 100000 /dev/zero | tr '\0' '['; head -c 100000 /dev/zero | tr '\0' ']'
  printf ', "height": 1, "depth": 1}, "components": []}'; } > build-fuzz/seeds/deep.popup.json
{ printf '{"format": "popup90/1", "name": "'; head -c 1000000 /dev/zero | tr '\0' n
  printf '", "base": {"width": 1, "height": 1, "depth": 1}, "components": []}'; } > build-fuzz/seeds/long_name.popup.json
{ printf '{"format": "popup90/1", "base": {"width": 100, "height": 70, "depth": 50}, "components": ['
  seq 1 2000 | sed 's/.*/{"id": &, "parent": 0, "fold": "base", "x": 1, "width": 2, "height": 3, "depth": 4}/' | paste -sd, -
  printf ']}'; } > build-fuzz/seeds/many.popup.json
printf '{"profiles": {"tpu": {"T": 2.4, "g_f": 0.3}, "thin": {"T_f": 0.1}}}' > build-fuzz/seeds/profiles.json
printf '{"fileFormatVersion": "1", "parameterSets": {"design": {"T": "2"}, "mine": {"T": "3"}}, "popup90-sets": ["design"]}' \
  > build-fuzz/seeds/sets.json
seed() {  # target -> seed files
  case $1 in
    design) ls examples/*/*.popup.json tests/bad/*.popup.json build-fuzz/seeds/*.popup.json ;;
    profiles) ls tests/bad/*profiles.json build-fuzz/seeds/*.json ;;
    layout) ls tests/bad/layout_garbage.txt; [ -f ../shared/data/reference/bunny_layout.txt ] && ls ../shared/data/reference/bunny_layout.txt || true ;;
    stl) ls tests/bad/*.stl 2>/dev/null | grep -v a_directory || true ;;
    off) ls tests/bad/*.off ;;
  esac
}
run_one() {
  local t=$1 corpus=build-fuzz/corpus/$1 crashes=build-fuzz/crashes/$1
  mkdir -p "$corpus" "$crashes"
  for f in $(seed "$t"); do [ -f "$f" ] && cp "$f" "$corpus/"; done
  # One job, leaks checked, 4 MB inputs at most, 10 s per input: a hang is a finding too. The
  # JSON readers get the dictionary of popup90's keys and of the shapes that broke them.
  local dict=()
  case $t in design|profiles) dict=(-dict=tests/fuzz/json.dict) ;; esac
  ASAN_OPTIONS=detect_leaks=1 ./build-fuzz/tests/fuzz/fuzz_"$t" "$corpus" "${dict[@]}" -max_total_time="$secs" -max_len=4000000 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$crashes/" -print_final_stats=1 > "build-fuzz/fuzz_$t.log" 2>&1 || true
  echo "fuzz_$t: $(grep -E '^stat::number_of_executed_units' "build-fuzz/fuzz_$t.log" | awk '{print $2}') executions," \
       "$(ls "$crashes" | wc -l) crash file(s), corpus $(ls "$corpus" | wc -l) (log build-fuzz/fuzz_$t.log)"
}
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if ((${#pids[@]} >= $(nproc))); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait
