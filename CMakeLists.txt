cmake_minimum_required(VERSION 3.22)
# VTK's config package needs the C language enabled.
project(bsolid VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "B-spline solids for anatomical muscle models")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BSOLID_BUILD_IO "Build bsolid::io (VTK, CGAL, OpenMesh, Ceres adapters) and the tools" ON)
option(BSOLID_BUILD_TESTS "Build the ctest suite" ON)
option(BSOLID_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(BSOLID_BUILD_PYTHON "Build the Python module bsolid (nanobind; pip install . sets it)" OFF)
option(BSOLID_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BSOLID_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(BSOLID_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BSOLID_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Coverage and ASan in the readers themselves, not only in the fuzz entry points.
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()
if(BSOLID_SANITIZE)
  # Every target, tests and tools alike; UB is an error (no recovery) so ctest sees it fail.
  # Two of UBSan's checks are left out: `null` and `alignment` instrument every pointer use in
  # Eigen's and CGAL's templates and double the compile time (g++ 12: 47 s against 92 s for
  # test_contour_cvsf.cpp at -O1), which CI's 90 minutes cannot hold. A null dereference still
  # fails under ASan (SEGV), and x86 forgives misalignment.
  # g++'s -Wmaybe-uninitialized is known to misfire on instrumented code (here inside OpenMesh's
  # property vectors); the Release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(glm REQUIRED)
find_package(TBB QUIET)

# ---- bsolid::core: header-only math (Eigen, GLM; TBB when present) ----
add_library(bsolid_core INTERFACE)
add_library(bsolid::core ALIAS bsolid_core)
set_target_properties(bsolid_core PROPERTIES EXPORT_NAME core)
target_include_directories(bsolid_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(bsolid_core INTERFACE cxx_std_20)
target_link_libraries(bsolid_core INTERFACE Eigen3::Eigen glm::glm)
# GLM_FORCE_XYZW_ONLY keeps glm::dvec3 a plain struct of three doubles that Eigen can map.
target_compile_definitions(bsolid_core INTERFACE GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
if(TBB_FOUND)
  target_link_libraries(bsolid_core INTERFACE TBB::tbb)
  target_compile_definitions(bsolid_core INTERFACE BSOLID_USE_TBB)
else()
  find_package(Threads REQUIRED)
  target_link_libraries(bsolid_core INTERFACE Threads::Threads)
endif()

set(BSOLID_WARNINGS -Wall -Wextra -Wpedantic)

# ---- bsolid::core_compiled: the same headers, their heavy linear algebra compiled once ----
# Eigen's sparse and eigenvalue solvers (include/bsolid/detail/sparse_lu.hpp, sparse_ldlt.hpp,
# symmetric_eigen3.hpp) and the evaluation
# kernels are defined in this static library instead of in every file that includes the headers
# (as fmt offers fmt::fmt beside fmt::fmt-header-only): BSOLID_COMPILED_CORE makes the headers
# declare them only. The results are the same; the compile time of a file is about half.
add_library(bsolid_core_compiled STATIC src/core/solvers.cpp src/core/solid_kernels.cpp)
add_library(bsolid::core_compiled ALIAS bsolid_core_compiled)
set_target_properties(bsolid_core_compiled PROPERTIES EXPORT_NAME core_compiled
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(bsolid_core_compiled PUBLIC bsolid_core)
target_compile_definitions(bsolid_core_compiled PUBLIC BSOLID_COMPILED_CORE)
target_compile_options(bsolid_core_compiled PRIVATE ${BSOLID_WARNINGS})

install(TARGETS bsolid_core bsolid_core_compiled EXPORT bsolidCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# include/bsolid/view/ belongs to bsolid_view, which the tools link and the package does not ship.
install(DIRECTORY include/bsolid DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN view EXCLUDE)

if(BSOLID_BUILD_IO)
  add_subdirectory(src)
  add_subdirectory(tools)
  if(BSOLID_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
elseif(BSOLID_BUILD_PYTHON)
  message(FATAL_ERROR "BSOLID_BUILD_PYTHON needs BSOLID_BUILD_IO")
endif()

if(BSOLID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BSOLID_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BSOLID_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# ---- the CMake package: find_package(bsolid CONFIG) ----
set(BSOLID_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bsolid)
install(EXPORT bsolidCoreTargets NAMESPACE bsolid:: DESTINATION ${BSOLID_CMAKE_DIR})
if(BSOLID_BUILD_IO)
  install(EXPORT bsolidIoTargets NAMESPACE bsolid:: DESTINATION ${BSOLID_CMAKE_DIR})
endif()
configure_package_config_file(cmake/bsolidConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bsolidConfig.cmake INSTALL_DESTINATION ${BSOLID_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bsolidConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bsolidConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bsolidConfigVersion.cmake
        DESTINATION ${BSOLID_CMAKE_DIR})
