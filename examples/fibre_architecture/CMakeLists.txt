# Fibre architecture and an isometric contraction with the math alone (no VTK needed), through the
# compiled core (bsolid::core_compiled: the same headers, Eigen's solvers compiled once in the
# library; examples/core_fit uses the header-only bsolid::core). Build against an installed bsolid with
#   cmake -S examples/fibre_architecture -B build-fibres -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-fibres && build-fibres/fibre_architecture
cmake_minimum_required(VERSION 3.22)
project(bsolid_fibre_architecture LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(bsolid CONFIG REQUIRED COMPONENTS core)
add_executable(fibre_architecture fibre_architecture.cpp)
target_link_libraries(fibre_architecture PRIVATE bsolid::core_compiled)
