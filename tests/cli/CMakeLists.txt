# Command-line tests (CONTRACT.md §4): the built `navcore` on the bundled
# scenes, on small Moving AI files, and on bad input, which must give exit
# status 2 and one line on stderr. Each case runs check_cli.cmake.
set(cli_data ${CMAKE_CURRENT_SOURCE_DIR}/data)

# navcore_cli_test(NAME name EXIT 0|2 ARGS a b ... [STDERR regex] [LINES n]
#                  [SCENE file] [STATUSES s1 s2 ...] [NO_PATH] [STDOUT regex])
function(navcore_cli_test)
  cmake_parse_arguments(T "NO_PATH" "NAME;EXIT;STDERR;STDOUT;LINES;SCENE" "ARGS;STATUSES" ${ARGN})
  list(JOIN T_ARGS "|" args)
  set(defs -DNAVCORE=$<TARGET_FILE:navcore_cli> "-DARGS=${args}" -DEXPECT_EXIT=${T_EXIT})
  if(DEFINED T_STDERR)
    list(APPEND defs "-DSTDERR_REGEX=${T_STDERR}")
  endif()
  if(DEFINED T_STDOUT)
    list(APPEND defs "-DSTDOUT_REGEX=${T_STDOUT}")
  endif()
  if(DEFINED T_LINES)
    list(APPEND defs -DEXPECT_LINES=${T_LINES})
  endif()
  if(DEFINED T_SCENE)
    list(APPEND defs "-DLINES_FROM_SCENE=${T_SCENE}")
  endif()
  if(DEFINED T_STATUSES)
    list(JOIN T_STATUSES "|" statuses)
    list(APPEND defs "-DEXPECT_STATUSES=${statuses}")
  endif()
  if(T_NO_PATH)
    list(APPEND defs -DNO_PATH=ON)
  endif()
  add_test(NAME cli.${T_NAME} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
  set_tests_properties(cli.${T_NAME} PROPERTIES TIMEOUT 300 LABELS cli)
endfunction()

# ---- good input -------------------------------------------------------------
file(GLOB scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scenes/*.json)
list(FILTER scenes EXCLUDE REGEX "/expected\\.json$")
foreach(scene IN LISTS scenes)
  get_filename_component(name ${scene} NAME_WE)
  navcore_cli_test(NAME scene.${name} EXIT 0 ARGS path --scene ${scene} SCENE ${scene})
  navcore_cli_test(NAME scene.${name}.no_path EXIT 0 ARGS path --scene ${scene} --no-path SCENE ${scene} NO_PATH)
endforeach()
set(rooms ${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json)
navcore_cli_test(NAME rooms.statuses EXIT 0 ARGS path --scene ${rooms}
  STATUSES found found unreachable unreachable goal_blocked start_blocked)
navcore_cli_test(NAME rooms.dijkstra EXIT 0 ARGS path --scene ${rooms} --algorithm dijkstra
  STATUSES found found unreachable unreachable goal_blocked start_blocked)
navcore_cli_test(NAME rooms.snap EXIT 0 ARGS path --scene ${rooms} --snap SCENE ${rooms})
navcore_cli_test(NAME rooms.radius EXIT 0 ARGS path --scene ${rooms} --radius 0.25 SCENE ${rooms})
navcore_cli_test(NAME rooms.theta EXIT 0 ARGS path --scene ${rooms} --graph theta:12
  STATUSES found found unreachable unreachable goal_blocked start_blocked)
navcore_cli_test(NAME rooms.yao EXIT 0 ARGS path --scene ${rooms} --graph yao:8
  STATUSES found found unreachable unreachable goal_blocked start_blocked)
navcore_cli_test(NAME rooms.theta.smooth EXIT 0 ARGS path --scene ${rooms} --graph theta:7 --smooth
  STDOUT "\"unsmoothed_length\":[0-9]" SCENE ${rooms})
navcore_cli_test(NAME map.small EXIT 0 ARGS path --map ${cli_data}/small.map --scen ${cli_data}/small.map.scen
  STATUSES found found start_blocked)
navcore_cli_test(NAME map.small.lattice EXIT 0
  ARGS path --map ${cli_data}/small.map --scen ${cli_data}/small.map.scen --lattice --no-path LINES 3 NO_PATH)
if(EXISTS ${NAVCORE_MOVINGAI_DIR}/dao/arena.map)
  navcore_cli_test(NAME map.arena EXIT 0 ARGS path --map ${NAVCORE_MOVINGAI_DIR}/dao/arena.map
    --scen ${NAVCORE_MOVINGAI_DIR}/dao/arena.map.scen --lattice --no-path LINES 160 NO_PATH)
endif()
navcore_cli_test(NAME help EXIT 0 ARGS path --help STDOUT "--scene")
# navcore bench (issue 8) on the first 20 scenarios of dao/arena: the rows of
# every default system in order, 20 queries each, the visibility row's
# "> 1e-6", "ref not optimal" and "failures" all 0, then the stretch and
# target tables. CMake's regex has no {n}, hence the repeated cells.
if(EXISTS ${NAVCORE_MOVINGAI_DIR}/dao/arena.map AND EXISTS ${NAVCORE_MOVINGAI_DIR}/reference/polyanya-lengths/arena.csv)
  set(cell "[^|]*\\|")
  string(REPEAT "${cell}" 10 ten_cells)
  navcore_cli_test(NAME bench.arena EXIT 0 ARGS bench --movingai ${NAVCORE_MOVINGAI_DIR} --maps dao/arena
    --max-queries 20 STDOUT "\\| arena \\| navcore \\| [0-9]+ nodes, [0-9]+ edges \\|${cell}${cell} 20 \\|${ten_cells} 0 \\| 0 \\| 0 \\|.*\\| arena \\| theta:8 \\|.*\\| arena \\| theta:12 \\|.*\\| arena \\| theta:16 \\|.*smoothed p99.*issue 8's targets")
  navcore_cli_test(NAME bench.csv EXIT 0 ARGS bench --movingai ${NAVCORE_MOVINGAI_DIR} --maps dao/arena
    --max-queries 3 --systems theta:12 --csv ${CMAKE_CURRENT_BINARY_DIR}/bench_arena.csv STDOUT "\\| arena \\| theta:12 \\|")
  navcore_cli_test(NAME bench.missing_map EXIT 2 ARGS bench --movingai ${NAVCORE_MOVINGAI_DIR} --maps dao/none
    STDERR "none.map: cannot open")
  navcore_cli_test(NAME bench.detour_is_not_here EXIT 2 ARGS bench --movingai ${NAVCORE_MOVINGAI_DIR} --systems detour
    STDERR "\"detour\" is not a navcore system")
  navcore_cli_test(NAME bench.bad_theta EXIT 2 ARGS bench --movingai ${NAVCORE_MOVINGAI_DIR} --systems theta:1
    STDERR "--systems: graph \"theta:1\"")
endif()
# Clearance and waypoint roadmaps (--graph clearance|gabriel|rng): the same
# statuses as the visibility graph on rooms.json; the sample level's waypoints.
navcore_cli_test(NAME rooms.clearance EXIT 0 ARGS path --scene ${rooms} --graph clearance
  STATUSES found found unreachable unreachable goal_blocked start_blocked)
navcore_cli_test(NAME rooms.clearance.radius EXIT 0 ARGS path --scene ${rooms} --graph clearance --radius 0.25
  SCENE ${rooms})
navcore_cli_test(NAME map.small.clearance EXIT 0 ARGS path --map ${cli_data}/small.map --scen ${cli_data}/small.map.scen
  --graph clearance STATUSES found found start_blocked)
set(level ${PROJECT_SOURCE_DIR}/assets/samples/sample_level.json)
foreach(kind clearance gabriel rng)
  navcore_cli_test(NAME level.${kind} EXIT 0 ARGS path --scene ${level} --graph ${kind} STATUSES found found found)
endforeach()
navcore_cli_test(NAME bad.waypoints_duplicate EXIT 2 ARGS path --scene ${cli_data}/waypoints_duplicate.json
  STDERR "waypoints_duplicate.json: waypoints 0 and 2 are the same point")
navcore_cli_test(NAME bad.waypoints_shape EXIT 2 ARGS path --scene ${cli_data}/waypoints_bad.json
  STDERR "waypoints_bad.json: waypoint 1: must be \\[x, y\\] with two numbers")
navcore_cli_test(NAME graph.clearance_is_no_point_kind EXIT 2 ARGS graph --points ${cli_data}/points5.json --kind clearance
  STDERR "kind")

# ---- input errors: exit 2, one line naming the file and the item ----------------
navcore_cli_test(NAME bad.empty EXIT 2 ARGS path --scene ${cli_data}/empty.json STDERR "empty.json: empty file")
navcore_cli_test(NAME bad.truncated EXIT 2 ARGS path --scene ${cli_data}/truncated.json
  STDERR "truncated.json: not valid JSON: line 1, column [0-9]+")
navcore_cli_test(NAME bad.garbage EXIT 2 ARGS path --scene ${cli_data}/garbage.bin STDERR "garbage.bin: not valid JSON")
navcore_cli_test(NAME bad.nan EXIT 2 ARGS path --scene ${cli_data}/nan.json STDERR "nan.json: not valid JSON")
navcore_cli_test(NAME bad.huge_coordinate EXIT 2 ARGS path --scene ${cli_data}/huge_coordinate.json
  STDERR "huge_coordinate.json: obstacle 0 \\(\"far\"\\): vertex 1 coordinate is out of range")
navcore_cli_test(NAME bad.unknown_format EXIT 2 ARGS path --scene ${cli_data}/unknown_format.json
  STDERR "unknown_format.json: unknown format \"navcore.scene/7\"")
navcore_cli_test(NAME bad.self_intersecting EXIT 2 ARGS path --scene ${cli_data}/self_intersecting.json
  STDERR "self_intersecting.json: obstacle 1 \\(\"crate-1\"\\): self-intersecting polygon \\(edges 0 and 2 cross\\)")
navcore_cli_test(NAME bad.query_out_of_range EXIT 2 ARGS path --scene ${cli_data}/query_out_of_range.json
  STDERR "query_out_of_range.json: query 0 \\(\"q\"\\): goal coordinate is out of range")
navcore_cli_test(NAME bad.graph EXIT 2 ARGS path --scene ${rooms} --graph theta:1
  STDERR "--graph: graph \"theta:1\": the cone count M must be an integer from 2 to 1024")
navcore_cli_test(NAME bad.missing_file EXIT 2 ARGS path --scene ${cli_data}/no_such_file.json
  STDERR "no_such_file.json: cannot open")
navcore_cli_test(NAME bad.directory EXIT 2 ARGS path --scene ${cli_data} STDERR "data: cannot read")
navcore_cli_test(NAME bad.map_truncated EXIT 2 ARGS path --map ${cli_data}/truncated.map --scen ${cli_data}/small.map.scen
  STDERR "truncated.map: truncated")
navcore_cli_test(NAME bad.scen_wrong_size EXIT 2 ARGS path --map ${cli_data}/small.map --scen ${cli_data}/wrong_size.map.scen
  STDERR "wrong_size.map.scen: scenario 0 is for a 5x5 map")
navcore_cli_test(NAME bad.scen_columns EXIT 2 ARGS path --map ${cli_data}/small.map --scen ${cli_data}/bad_columns.map.scen
  STDERR "bad_columns.map.scen:2: expected 9 columns")
navcore_cli_test(NAME bad.scen_missing EXIT 2 ARGS path --map ${cli_data}/small.map --scen ${cli_data}/none.scen
  STDERR "none.scen: cannot open")

# ---- usage errors: exit 2 as well -------------------------------------------
navcore_cli_test(NAME usage.graph_unknown EXIT 2 ARGS path --scene ${rooms} --graph delaunay STDERR "--graph: unknown graph")
navcore_cli_test(NAME usage.graph_cones EXIT 2 ARGS path --scene ${rooms} --graph theta:1 STDERR "--graph: graph \"theta:1\"")
navcore_cli_test(NAME usage.graph_garbage EXIT 2 ARGS path --scene ${rooms} --graph yao:x STDERR "--graph")
navcore_cli_test(NAME usage.radius_negative EXIT 2 ARGS path --scene ${rooms} --radius -1 STDERR "--radius")
navcore_cli_test(NAME usage.radius_nan EXIT 2 ARGS path --scene ${rooms} --radius nan STDERR "radius")
navcore_cli_test(NAME usage.radius_text EXIT 2 ARGS path --scene ${rooms} --radius wide STDERR "radius")
navcore_cli_test(NAME usage.algorithm EXIT 2 ARGS path --scene ${rooms} --algorithm bfs STDERR "algorithm")
navcore_cli_test(NAME usage.no_subcommand EXIT 2 ARGS --scene ${rooms})
navcore_cli_test(NAME usage.nothing EXIT 2 ARGS "")
navcore_cli_test(NAME usage.no_input EXIT 2 ARGS path STDERR "give --scene")
navcore_cli_test(NAME usage.scene_and_map EXIT 2 ARGS path --scene ${rooms} --map ${cli_data}/small.map
  --scen ${cli_data}/small.map.scen)
navcore_cli_test(NAME usage.map_without_scen EXIT 2 ARGS path --map ${cli_data}/small.map)
navcore_cli_test(NAME usage.unknown_option EXIT 2 ARGS path --scene ${rooms} --fast)

# ---- navcore graph (CONTRACT.md §6) ----------------------------------------
# Five points: a unit square and an inner point near its centre. Delaunay:
# the four sides and the four spokes (the inner point is not cocircular);
# Gabriel drops the side (0,1) whose diametral disk holds (0.5, 0.4); RNG
# keeps just the spokes.
navcore_cli_test(NAME graph.delaunay EXIT 0 ARGS graph --points ${cli_data}/points5.json --kind delaunay
                 STDOUT "^\\{\"edges\": \\[\\[0, 1\\], \\[0, 2\\], \\[0, 4\\], \\[1, 3\\], \\[1, 4\\], \\[2, 3\\], \\[2, 4\\], \\[3, 4\\]\\]\\}")
navcore_cli_test(NAME graph.gabriel EXIT 0 ARGS graph --points ${cli_data}/points5.json --kind gabriel
                 STDOUT "^\\{\"edges\": \\[\\[0, 2\\], \\[0, 4\\], \\[1, 3\\], \\[1, 4\\], \\[2, 3\\], \\[2, 4\\], \\[3, 4\\]\\]\\}")
navcore_cli_test(NAME graph.rng EXIT 0 ARGS graph --points ${cli_data}/points5.json --kind rng
                 STDOUT "^\\{\"edges\": \\[\\[0, 4\\], \\[1, 4\\], \\[2, 4\\], \\[3, 4\\]\\]\\}")
navcore_cli_test(NAME graph.theta EXIT 0 ARGS graph --points ${cli_data}/points5.json --kind theta:8 STDOUT "^\\{\"edges\": \\[")
navcore_cli_test(NAME graph.yao EXIT 0 ARGS graph --points ${cli_data}/points5.json --kind yao:8 STDOUT "^\\{\"edges\": \\[")
navcore_cli_test(NAME graph.bad_kind EXIT 2 ARGS graph --points ${cli_data}/points5.json --kind theta:1 STDERR "kind")
navcore_cli_test(NAME graph.duplicate EXIT 2 ARGS graph --points ${cli_data}/points_duplicate.json --kind delaunay STDERR "points_duplicate")
navcore_cli_test(NAME graph.not_json EXIT 2 ARGS graph --points ${cli_data}/garbage.bin --kind rng STDERR "garbage")
navcore_cli_test(NAME path.sweep_builder EXIT 0 ARGS path --scene ${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json --build sweep
                 SCENE ${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json)

# ---- navcore run (CONTRACT.md §5) ------------------------------------------
file(GLOB scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scripts/*.json)
foreach(script IN LISTS scripts)
  get_filename_component(name ${script} NAME_WE)
  navcore_cli_test(NAME run.${name} EXIT 0 ARGS run ${script} STDOUT "^\\{\"tick\":[0-9]+,\"version\":[0-9]+,\"expansions\":")
endforeach()
navcore_cli_test(NAME run.not_json EXIT 2 ARGS run ${cli_data}/garbage.bin STDERR "garbage")
navcore_cli_test(NAME run.scene_not_script EXIT 2 ARGS run ${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json STDERR "navcore.script/1")
navcore_cli_test(NAME run.missing EXIT 2 ARGS run ${cli_data}/no_such_script.json STDERR "no_such_script")
