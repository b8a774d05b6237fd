# The Python module bsolid._bsolid (nanobind), linked statically against bsolid::io. Built by
# `pip install .` (scikit-build-core, pyproject.toml) or by -DBSOLID_BUILD_PYTHON=ON.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# nanobind comes from PyPI (pip install nanobind): ask the interpreter where its CMake files are.
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_DIR
                  RESULT_VARIABLE nanobind_found)
  if(NOT nanobind_found EQUAL 0)
    message(FATAL_ERROR "BSOLID_BUILD_PYTHON: nanobind is not installed for ${Python_EXECUTABLE} "
                        "(pip install nanobind)")
  endif()
endif()
find_package(nanobind CONFIG REQUIRED)

# NOMINSIZE: nanobind compiles for size (-Os) by default, which made the header math (evaluate_grid,
# the fits) 3-5x slower than the C++ build.
nanobind_add_module(_bsolid NB_STATIC NOMINSIZE src/bsolid_py.cpp)
target_link_libraries(_bsolid PRIVATE bsolid::bsolid)
target_compile_options(_bsolid PRIVATE ${BSOLID_WARNINGS})
target_compile_definitions(_bsolid PRIVATE BSOLID_PY_VERSION="${PROJECT_VERSION}")

# The package beside the module in the build tree, so that PYTHONPATH=build/python works.
set(BSOLID_PY_FILES bsolid/__init__.py bsolid/py.typed)
foreach(f ${BSOLID_PY_FILES})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()
set_target_properties(_bsolid PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bsolid)

# Type stubs from the built module (nanobind's stubgen).
nanobind_add_stub(_bsolid_stub MODULE bsolid._bsolid OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bsolid/_bsolid.pyi
                  PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR} DEPENDS _bsolid)

install(TARGETS _bsolid LIBRARY DESTINATION bsolid COMPONENT python)
install(FILES ${BSOLID_PY_FILES} DESTINATION bsolid COMPONENT python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bsolid/_bsolid.pyi DESTINATION bsolid COMPONENT python)
