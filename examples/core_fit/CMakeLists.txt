# An application that uses bsolid::core alone (no VTK needed): build against an installed bsolid with
#   cmake -S examples/core_fit -B build-core-fit -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-core-fit
cmake_minimum_required(VERSION 3.22)
project(bsolid_core_fit LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(bsolid CONFIG REQUIRED COMPONENTS core)
add_executable(core_fit core_fit.cpp)
target_link_libraries(core_fit PRIVATE bsolid::core)
