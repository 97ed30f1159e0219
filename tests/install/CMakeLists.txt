# A project outside screwdem that uses it through find_package: the test of
# the installed package (configured by tests/install/check.cmake).
cmake_minimum_required(VERSION 3.25)
project(screwdem_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(screwdem 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE screwdem::screwdem)
