# bsolid::io: compiled adapters to VTK, CGAL, OpenMesh, Ceres and JSON, in io/ (which mirrors
# include/bsolid/io/: io/X.cpp implements bsolid/io/X.hpp, io/inputs/ holds the input plug-ins and
# io/outputs/ the mesh writers). Their headers stay in these .cpp files; the public headers in
# include/bsolid/io/ include none of them. Private headers sit beside their sources and are
# included as "io/...".
set(BSOLID_VTK_COMPONENTS CommonCore CommonDataModel IOXML IOLegacy FiltersCore FiltersGeometry
    IOImage FiltersGeneral
    CACHE INTERNAL "VTK modules bsolid::io links")
# VTK's imported targets live in this folder's scope: the rendering modules of bsolid_view (view/)
# are found here first, so that their own dependencies (X11, GLEW) are found in this scope too.
set(BSOLID_VIEW_VTK_COMPONENTS RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
    InteractionStyle IOImage IOXML FiltersCore FiltersGeometry FiltersSources)
find_package(VTK 9 REQUIRED COMPONENTS ${BSOLID_VIEW_VTK_COMPONENTS})
find_package(VTK 9 REQUIRED COMPONENTS ${BSOLID_VTK_COMPONENTS})
find_package(CGAL REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
# Compressed label volumes are inflated once to check their length (VTK fills a short one with 0).
find_package(ZLIB REQUIRED)

file(GLOB_RECURSE BSOLID_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(bsolid_io ${BSOLID_IO_SOURCES})
add_library(bsolid::io ALIAS bsolid_io)
set_target_properties(bsolid_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_compile_options(bsolid_io PRIVATE ${BSOLID_WARNINGS})
target_include_directories(bsolid_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsolid_io PUBLIC bsolid_core_compiled
  PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL OpenMeshCore Ceres::ceres tinyxml2::tinyxml2
          ZLIB::ZLIB ${VTK_LIBRARIES})
target_compile_definitions(bsolid_io PRIVATE _USE_MATH_DEFINES)
# OpenMesh and VTK are shared libraries the static bsolid_io needs at link time of its users.
install(TARGETS bsolid_io EXPORT bsolidIoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

add_library(bsolid_all INTERFACE)
add_library(bsolid::bsolid ALIAS bsolid_all)
set_target_properties(bsolid_all PROPERTIES EXPORT_NAME bsolid)
target_link_libraries(bsolid_all INTERFACE bsolid_core_compiled bsolid_io)
install(TARGETS bsolid_all EXPORT bsolidIoTargets)

add_subdirectory(view)
