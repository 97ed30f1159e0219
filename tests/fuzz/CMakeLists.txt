# Fuzzing of the readers (scene, STL, OBJ, PLY, checkpoint): docs/fuzzing.md.
# One entry function per target (fuzz_<target>.cpp), used by
# - screwdem_fuzz_replay, built in every preset: ctest replays the committed
#   corpus tests/fuzz/corpus/<target>/ with it (under ASan and UBSan in the
#   sanitize preset);
# - screwdem_fuzz_<target>, libFuzzer binaries, built only with
#   SCREWDEM_FUZZ=ON and clang (the `fuzz` preset), and the `fuzz` target
#   that runs each for a bounded time (tools/fuzz/run.sh).
option(SCREWDEM_FUZZ "Build the libFuzzer harnesses (clang; the fuzz preset)" OFF)
set(SCREWDEM_FUZZ_TARGETS scene stl obj ply checkpoint)

add_library(screwdem_fuzz_entries STATIC scratch_dir.cpp fuzz_mesh.cpp fuzz_scene.cpp
  fuzz_stl.cpp fuzz_obj.cpp fuzz_ply.cpp fuzz_checkpoint.cpp)
target_include_directories(screwdem_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(screwdem_fuzz_entries PUBLIC screwdem PRIVATE screwdem_flags screwdem_hdf5)

add_executable(screwdem_fuzz_replay replay_main.cpp)
target_link_libraries(screwdem_fuzz_replay PRIVATE screwdem_fuzz_entries screwdem_flags)
foreach(target ${SCREWDEM_FUZZ_TARGETS})
  add_test(NAME fuzz_replay_${target}
    COMMAND screwdem_fuzz_replay ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 600 LABELS fuzz
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

if(SCREWDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SCREWDEM_FUZZ=ON needs clang (libFuzzer): use the fuzz preset")
  endif()
  # the library itself is built with -fsanitize=fuzzer-no-link (the preset's
  # flags), so the fuzzer sees its coverage; these link libFuzzer's main
  foreach(target ${SCREWDEM_FUZZ_TARGETS})
    add_executable(screwdem_fuzz_${target} libfuzzer_main.cpp)
    target_compile_definitions(screwdem_fuzz_${target} PRIVATE
      SCREWDEM_FUZZ_ENTRY=screwdem::fuzz::${target})
    target_link_libraries(screwdem_fuzz_${target} PRIVATE screwdem_fuzz_entries screwdem_flags)
    target_link_options(screwdem_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND SCREWDEM_FUZZ_BINARIES screwdem_fuzz_${target})
  endforeach()
  # `cmake --build --preset fuzz --target fuzz`: each target for
  # SCREWDEM_FUZZ_SECONDS (default 60), not part of ctest
  set(SCREWDEM_FUZZ_SECONDS 60 CACHE STRING "Seconds per target for the fuzz target")
  add_custom_target(fuzz
    COMMAND ${PROJECT_SOURCE_DIR}/tools/fuzz/run.sh --build ${PROJECT_BINARY_DIR}
            --seconds ${SCREWDEM_FUZZ_SECONDS}
    DEPENDS ${SCREWDEM_FUZZ_BINARIES}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL)
endif()
