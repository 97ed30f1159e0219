# One Catch2 executable with every test file; ctest runs each TEST_CASE on
# its own (catch_discover_tests), so `ctest -j` spreads them over cores.
# Test files are named after the library header they test: test_<header>.cpp.
list(APPEND CMAKE_MODULE_PATH ${Catch2_DIR})
include(Catch)
file(GLOB SCREWDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(screwdem_tests test_main.cpp ${SCREWDEM_TEST_SOURCES})
target_include_directories(screwdem_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(screwdem_tests PRIVATE screwdem screwdem_flags Catch2::Catch2)
target_compile_definitions(screwdem_tests PRIVATE
  SCREWDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SCREWDEM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SCREWDEM_CLI="$<TARGET_FILE:screwdem_cli>")
add_dependencies(screwdem_tests screwdem_cli)
# --warn NoTests: a ctest entry whose name matches no test case fails
# instead of passing without running anything
catch_discover_tests(screwdem_tests
  EXTRA_ARGS --warn NoTests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES TIMEOUT 600)

# the installed package works from another project (find_package(screwdem))
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600 LABELS install)

# each layer includes only its own third-party headers (the build enforces
# the includes between layers; system headers it cannot hide)
add_test(NAME layer_libraries COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check/layer_libraries.sh)
set_tests_properties(layer_libraries PROPERTIES LABELS layers)

# no function in lib/ over 120 lines unless a "long:" comment in it says why;
# the self check shows the check fails on one (a constructed tree)
add_test(NAME long_functions COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check/long_functions.py)
add_test(NAME long_functions_self_check
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check/long_functions_self_check.sh)
set_tests_properties(long_functions long_functions_self_check PROPERTIES LABELS layers)

# every relative link and #anchor of the Markdown pages resolves (a results
# folder's report.md included: its pictures are committed with it)
add_test(NAME doc_links COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_doc_links.py)
set_tests_properties(doc_links PROPERTIES LABELS docs)
add_subdirectory(fuzz)  # the fuzz corpus replay; libFuzzer binaries with SCREWDEM_FUZZ=ON

# the Python package (python/): pytest against runs of the binary built here
add_subdirectory(${PROJECT_SOURCE_DIR}/python/tests ${CMAKE_CURRENT_BINARY_DIR}/python)

# the main job's output opened as a user opens it: a tiny feeder run, then
# ParaView's pvbatch headless (skipped, exit 77, where ParaView is missing)
add_test(NAME paraview_opens_the_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview/open_run.sh $<TARGET_FILE:screwdem_cli>
          ${PROJECT_BINARY_DIR}/test-output/paraview)
set_tests_properties(paraview_opens_the_run PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS paraview)
