#!/usr/bin/env bash
# The main demo, from a fresh machine: install what is missing, build the
# release preset, run the headless agent simulation on the default level
# (assets/levels/arena.json; pictures in build/pictures/), then the navcore
# command line on a bundled scene, printing one JSON line per path query
# (CONTRACT.md §4). Arguments go to headless_sim, e.g.
#   bash scripts/demo.sh --level assets/levels/maze.json --agents 40
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target navcore_cli headless_sim
echo
echo "== headless_sim $* (agents on a Box2D level, budgeted path queries)"
./build/release/demos/headless_sim/headless_sim --out build/pictures "$@" || echo "headless_sim: exit status $? (3: some agents did not arrive)"
scene=assets/scenes/rooms.json
echo
echo "== navcore path --scene $scene"
./build/release/demos/cli/navcore path --scene "$scene"
movingai=${NAVCORE_MOVINGAI_DIR:-../shared/movingai}
if [ -f "$movingai/dao/arena.map" ]; then
  echo
  echo "== navcore path --map $movingai/dao/arena.map --scen ... --lattice (first 5 scenarios)"
  ./build/release/demos/cli/navcore path --map "$movingai/dao/arena.map" --scen "$movingai/dao/arena.map.scen" --lattice | head -n 5
fi
