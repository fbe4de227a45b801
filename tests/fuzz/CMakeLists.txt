# libFuzzer targets, one per parser and one for the geometry behind a query
# (fuzz_world) (NAVCORE_BUILD_FUZZ=ON, clang; preset `fuzz`). The libraries
# under test are instrumented too (fuzzer-no-link), so the fuzzer sees
# coverage inside them. Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NAVCORE_BUILD_FUZZ needs clang (libFuzzer); configure with the `fuzz` preset")
endif()

set(navcore_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
foreach(lib navcore navcore_io)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${navcore_fuzz_sanitizers})
endforeach()

foreach(name fuzz_scene_json fuzz_movingai_map fuzz_movingai_scen fuzz_script_json fuzz_world)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE navcore::io)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${navcore_fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${navcore_fuzz_sanitizers})
  navcore_target_warnings(${name})
endforeach()

# The R.U.B.E. scene loader lives in navcore::box2d (needs Box2D).
if(TARGET navcore_box2d)
  target_compile_options(navcore_box2d PRIVATE -fsanitize=fuzzer-no-link ${navcore_fuzz_sanitizers})
  add_executable(fuzz_rube_json fuzz_rube_json.cpp)
  target_link_libraries(fuzz_rube_json PRIVATE navcore::box2d)
  target_compile_options(fuzz_rube_json PRIVATE -fsanitize=fuzzer ${navcore_fuzz_sanitizers})
  target_link_options(fuzz_rube_json PRIVATE -fsanitize=fuzzer ${navcore_fuzz_sanitizers})
  navcore_target_warnings(fuzz_rube_json)
endif()
