# Tests mirror include/photon/: one executable per folder, sharing one prebuilt Catch2 main.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

add_library(photon_catch_main STATIC catch_main.cpp)
target_link_libraries(photon_catch_main PUBLIC Catch2::Catch2)
target_compile_features(photon_catch_main PUBLIC cxx_std_20)

set(PHOTON_SCENES_DIR ${PROJECT_SOURCE_DIR}/scenes)
set(PHOTON_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# photon_add_test(NAME SOURCES... [LIBS libs...]): a Catch2 executable over photon::photon, with
# warnings as errors, registered with ctest test by test.
function(photon_add_test name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE photon::photon photon_catch_main photon_warnings ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE
    PHOTON_SCENES_DIR="${PHOTON_SCENES_DIR}" PHOTON_TEST_DATA_DIR="${PHOTON_TEST_DATA_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}/" PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir layout math random scene trace store map io render examples conformance check)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(PHOTON_WITH_CGAL AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/CMakeLists.txt)
  add_subdirectory(oracle)
endif()
if(PHOTON_WITH_OPENMESH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/CMakeLists.txt)
  add_subdirectory(mesh)
endif()
if(PHOTON_WITH_MPI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/CMakeLists.txt)
  add_subdirectory(mpi)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
