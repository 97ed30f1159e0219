# The screw design generator: design files -> watertight blade + shaft meshes.
file(GLOB SCREWDEM_SCREWS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(screwdem_screws STATIC ${SCREWDEM_SCREWS_SOURCES})
add_library(screwdem::screws ALIAS screwdem_screws)
target_include_directories(screwdem_screws PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/screwdem>)
target_link_libraries(screwdem_screws PUBLIC screwdem PRIVATE $<BUILD_INTERFACE:screwdem_flags>
  tomlplusplus::tomlplusplus)
