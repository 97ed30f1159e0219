# screwdem: DEM for screw feeders on signed-distance-field geometry.
cmake_minimum_required(VERSION 3.25)
project(screwdem VERSION 0.1.0 LANGUAGES C CXX) # C: FindHDF5 needs it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# options: one prefix, extras off by default
option(SCREWDEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SCREWDEM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SCREWDEM_WERROR "Treat warnings as errors" OFF)
# the build machine runs what it builds (setup.sh, CI): use its vector units.
# Turn off to build binaries for other machines.
option(SCREWDEM_NATIVE "Tune for the build machine (-march=native)" ON)

# ccache, when present, makes rebuilds between sessions cheap
find_program(SCREWDEM_CCACHE ccache)
if(SCREWDEM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SCREWDEM_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${SCREWDEM_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/lib/cmake"
     "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")
include(ScrewdemDependencies)
include(ScrewdemWarnings)

add_subdirectory(lib)
add_subdirectory(tools)
if(SCREWDEM_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  add_subdirectory(tests)
endif()

include(ScrewdemInstall)
