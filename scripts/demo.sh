#!/usr/bin/env bash
# The main demo, from a fresh machine: install what is missing, build the
# release preset, and run the navcore command line on a bundled level,
# printing one JSON line per path query (CONTRACT.md §4).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target navcore_cli
scene=${1:-assets/scenes/rooms.json}
echo
echo "== navcore path --scene $scene"
./build/release/demos/cli/navcore path --scene "$scene"
movingai=${NAVCORE_MOVINGAI_DIR:-../shared/movingai}
if [ -f "$movingai/dao/arena.map" ]; then
  echo
  echo "== navcore path --map $movingai/dao/arena.map --scen ... --lattice (first 5 scenarios)"
  ./build/release/demos/cli/navcore path --map "$movingai/dao/arena.map" --scen "$movingai/dao/arena.map.scen" --lattice | head -n 5
fi
