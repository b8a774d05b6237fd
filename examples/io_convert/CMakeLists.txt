# An application that uses bsolid::io: build against an installed bsolid with
#   cmake -S examples/io_convert -B build-io-convert -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-io-convert
cmake_minimum_required(VERSION 3.22)
project(bsolid_io_convert LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(bsolid CONFIG REQUIRED)
add_executable(io_convert io_convert.cpp)
target_link_libraries(io_convert PRIVATE bsolid::bsolid)
