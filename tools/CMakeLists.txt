# Command-line tools: thin front ends that parse, call the library, report.
find_package(CLI11 REQUIRED)
foreach(tool bsfit bsinfo bsfibres bsembed bsdeform bssim bsosim)
  add_executable(${tool} ${tool}.cpp common.cpp fold_report.cpp)
  target_link_libraries(${tool} PRIVATE bsolid::bsolid CLI11::CLI11)
  target_compile_options(${tool} PRIVATE ${BSOLID_WARNINGS})
  target_compile_definitions(${tool} PRIVATE BSOLID_VERSION="${PROJECT_VERSION}")
  install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# The tools that draw link bsolid_view (VTK rendering, X) as well.
foreach(tool bsrender bssketch)
  add_executable(${tool} ${tool}.cpp common.cpp fold_report.cpp)
  target_link_libraries(${tool} PRIVATE bsolid::bsolid bsolid::view CLI11::CLI11)
  target_compile_options(${tool} PRIVATE ${BSOLID_WARNINGS})
  target_compile_definitions(${tool} PRIVATE BSOLID_VERSION="${PROJECT_VERSION}")
  install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# bsfit --labels: many labels of a segmentation at once.
target_sources(bsfit PRIVATE bsfit_labels.cpp)

# bsfit and bssketch share the --osim --bodies --coordinate options.
foreach(tool bsfit bssketch)
  target_sources(${tool} PRIVATE osim_options.cpp)
endforeach()
