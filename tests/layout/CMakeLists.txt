# The include graph by folder: no include runs up a floor (tests/layout/floors.cmake), and a tree
# where one does (tests/layout/upward: core including trace, an example including detail/) is refused.
add_test(NAME layout.floors
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/floors.cmake)
add_test(NAME layout.upward_include_refused
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/upward -P ${CMAKE_CURRENT_SOURCE_DIR}/floors.cmake)
set_tests_properties(layout.upward_include_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "core/photon.hpp: includes <photon/trace/walk.hpp>.*examples/uses_detail.cpp")
