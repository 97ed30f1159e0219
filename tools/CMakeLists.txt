# The one command, `screwdem`, with subcommands (run, bench, ...).
file(GLOB SCREWDEM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(screwdem_cli ${SCREWDEM_CLI_SOURCES})
set_target_properties(screwdem_cli PROPERTIES OUTPUT_NAME screwdem
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(screwdem_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(screwdem_cli PRIVATE screwdem screwdem_mpi screwdem_flags CLI11::CLI11)
