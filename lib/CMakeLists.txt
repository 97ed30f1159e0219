# The screwdem library: core, DEM, geometry, io and analysis, and the screw
# design generator of the top-level screws/ folder, in one target (scene files
# name screw designs, so io needs the generator and the generator needs core).
# Sources are listed by folder; OpenVDB headers stay inside geometry/*.cpp.
file(GLOB SCREWDEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/feeder/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/screws/*.cpp)

# the default scene is compiled in, so `screwdem run` works from any folder
set(SCREWDEM_DEFAULT_SCENE_FILE ${PROJECT_SOURCE_DIR}/data/scenes/feeder-reduced.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SCREWDEM_DEFAULT_SCENE_FILE})
file(READ ${SCREWDEM_DEFAULT_SCENE_FILE} SCREWDEM_DEFAULT_SCENE)
configure_file(io/builtin_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scene.cpp @ONLY)

# so are the shipped screw designs, by name
file(GLOB SCREWDEM_DESIGN_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/screws/designs/*.toml)
set(SCREWDEM_DESIGN_ENTRIES "")
foreach(design ${SCREWDEM_DESIGN_FILES})
  get_filename_component(design_name ${design} NAME_WE)
  file(READ ${design} design_text)
  string(APPEND SCREWDEM_DESIGN_ENTRIES
    "    {\"${design_name}\", R\"screwdem_design(${design_text})screwdem_design\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${design})
endforeach()
configure_file(io/builtin_designs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_designs.cpp @ONLY)

add_library(screwdem STATIC ${SCREWDEM_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/builtin_scene.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_designs.cpp)
add_library(screwdem::screwdem ALIAS screwdem)
# "core/..." from lib/, "screws/..." from the project root
target_include_directories(screwdem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/screwdem>)
target_link_libraries(screwdem
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:screwdem_flags> OpenVDB::openvdb TBB::tbb assimp::assimp
          screwdem_hdf5 tomlplusplus::tomlplusplus Threads::Threads)
set_target_properties(screwdem PROPERTIES POSITION_INDEPENDENT_CODE ON)
# a sanitized static library needs the sanitizer runtimes wherever it is
# linked, an installed package's consumers included
if(SCREWDEM_SANITIZE)
  target_link_options(screwdem INTERFACE -fsanitize=address,undefined)
endif()

# the sweep's message channel between MPI ranks: the only code that includes
# mpi.h, linked into the screwdem command only (without MPI, a stub that
# says how to get it); `screwdem sweep` calls MPI_Init only under mpirun
if(MPI_CXX_FOUND)
  add_library(screwdem_mpi STATIC app/mpi/mpi_channel.cpp)
  target_link_libraries(screwdem_mpi PRIVATE screwdem screwdem_flags MPI::MPI_CXX)
else()
  add_library(screwdem_mpi STATIC app/mpi/no_mpi_channel.cpp)
  target_link_libraries(screwdem_mpi PRIVATE screwdem screwdem_flags)
endif()
