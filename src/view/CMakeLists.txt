# bsolid_view: drawing with VTK's rendering modules (bsrender, bssketch). A library of its own so
# that bsolid::io and the tools that only compute link no OpenGL, X or fonts. Used by the tools of
# this build only: not installed.
# BSOLID_VIEW_VTK_COMPONENTS: see ../CMakeLists.txt. This call only sets VTK_LIBRARIES to them.
find_package(VTK 9 REQUIRED COMPONENTS ${BSOLID_VIEW_VTK_COMPONENTS})
find_package(X11 REQUIRED)

file(GLOB BSOLID_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bsolid_view STATIC ${BSOLID_VIEW_SOURCES})
add_library(bsolid::view ALIAS bsolid_view)
target_compile_options(bsolid_view PRIVATE ${BSOLID_WARNINGS})
# The io layer's private helpers ("io/vtk_util.hpp", ...).
target_include_directories(bsolid_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(bsolid_view PUBLIC bsolid_io PRIVATE nlohmann_json::nlohmann_json ${VTK_LIBRARIES} X11::X11)
# VTK's object factories (the OpenGL window, fonts, interactor styles) register through autoinit.
vtk_module_autoinit(TARGETS bsolid_view MODULES ${VTK_LIBRARIES})
