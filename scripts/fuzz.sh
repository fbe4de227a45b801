#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset `fuzz`, clang) and runs each for
# FUZZ_SECONDS seconds (default 30), seeded from assets/scenes, assets/scripts,
# assets/levels, tests/cli/data, tests/fuzz/rube, the small shared Moving AI
# files and (fuzz_world) fixed pseudo-random bytes. Corpora live in
# build/fuzz/corpus/ (never in shared/); crashes are written to
# build/fuzz/artifacts/ and make the script fail. Turn each finding into a
# regression test (tests/io for a parser, tests/unit for the library).
#
#   scripts/fuzz.sh                 # all targets, 30 s each
#   FUZZ_SECONDS=300 scripts/fuzz.sh fuzz_scene_json
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${FUZZ_SECONDS:-30}
jobs=${FUZZ_BUILD_JOBS:-2}
movingai=${NAVCORE_MOVINGAI_DIR:-$root/../shared/movingai}
build=$root/build/fuzz
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scene_json fuzz_movingai_map fuzz_movingai_scen fuzz_script_json fuzz_rube_json fuzz_world)

cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --parallel "$jobs" --target "${targets[@]}"

# Seeds: copies of small files only (large maps slow libFuzzer down).
seed_dir=$build/seeds
rm -rf "$seed_dir"
mkdir -p "$seed_dir"/{fuzz_scene_json,fuzz_movingai_map,fuzz_movingai_scen,fuzz_script_json,fuzz_rube_json,fuzz_world}
cp "$root"/assets/scenes/*.json "$root"/tests/cli/data/*.json "$seed_dir/fuzz_scene_json/"
cp "$root"/assets/scripts/*.json "$seed_dir/fuzz_script_json/"
cp "$root"/assets/levels/*.json "$root"/tests/fuzz/rube/*.json "$seed_dir/fuzz_rube_json/"
cp "$root"/tests/cli/data/*.map "$seed_dir/fuzz_movingai_map/"
cp "$root"/tests/cli/data/*.scen "$seed_dir/fuzz_movingai_scen/"
# fuzz_world reads bytes, not text: eight fixed pseudo-random 400-byte seeds,
# each a full world with queries and an edit. (A linear congruential
# generator in shell arithmetic, written as octal escapes: the same bytes
# with any awk, locale or printf.)
for i in 1 2 3 4 5 6 7 8; do
  state=$i escapes=
  for ((k = 0; k < 400; k++)); do
    state=$(((state * 1103515245 + 12345) % 2147483648))
    printf -v octal '%03o' $(((state >> 16) % 256))
    escapes+="\\0$octal"
  done
  printf '%b' "$escapes" >"$seed_dir/fuzz_world/seed$i"
done
if [ -d "$movingai" ]; then
  find "$movingai" -name '*.map' -size -16k -exec cp {} "$seed_dir/fuzz_movingai_map/" \;
  # The first lines of a few scenario files are enough.
  for f in "$movingai"/dao/arena.map.scen "$movingai"/bgmaps/AR0011SR.map.scen "$movingai"/gppc-maze/maze-400-4.map.scen; do
    [ -f "$f" ] && head -n 40 "$f" >"$seed_dir/fuzz_movingai_scen/$(basename "$f")"
  done
else
  echo "fuzz.sh: no Moving AI folder at $movingai; seeding from the bundled files only" >&2
fi

status=0
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t
  artifacts=$build/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  case $t in
    fuzz_scene_json | fuzz_script_json) dict=$root/tests/fuzz/scene_json.dict ;;
    fuzz_rube_json) dict=$root/tests/fuzz/rube_json.dict ;;
    fuzz_world) dict= ;;  # binary input: FuzzedDataProvider, no tokens
    *) dict=$root/tests/fuzz/movingai.dict ;;
  esac
  # A world reads a few hundred bytes at most; the rest of a longer input is unused.
  # (-len_control=0: full-length inputs from the start, not after a warm-up.)
  length_flags=(-max_len=65536)
  [ "$t" = fuzz_world ] && length_flags=(-max_len=1024 -len_control=0)
  dict_flag=()
  [ -n "$dict" ] && dict_flag=(-dict="$dict")
  echo "== $t: ${seconds}s"
  if ! "$build/tests/fuzz/$t" "$corpus" "$seed_dir/$t" ${dict_flag[@]+"${dict_flag[@]}"} -max_total_time="$seconds" "${length_flags[@]}" \
      -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 2>"$build/$t.log"; then
    echo "fuzz.sh: $t found a problem; see $build/$t.log and $artifacts/" >&2
    tail -n 40 "$build/$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$build/$t.log" | tail -n 2
  fi
done
exit $status
