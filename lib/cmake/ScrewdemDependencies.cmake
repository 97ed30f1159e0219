# Every dependency comes from Debian 12's packages (see setup.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(assimp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# FindHDF5 gives variables; wrap them in one imported target
if(NOT TARGET screwdem_hdf5)
  add_library(screwdem_hdf5 INTERFACE IMPORTED)
  target_include_directories(screwdem_hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(screwdem_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
  target_compile_definitions(screwdem_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
endif()
