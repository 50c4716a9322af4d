# Tests mirror include/photon/: one executable per folder, sharing one prebuilt Catch2 main.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

add_library(photon_catch_main STATIC catch_main.cpp)
target_link_libraries(photon_catch_main PUBLIC Catch2::Catch2)
target_compile_features(photon_catch_main PUBLIC cxx_std_20)
# The main is Catch2's whole runner (25 s at -O3, the longest compile in the tree); at -O1 it takes
# 17 s. The assertions themselves are compiled in each test source, at the build's level.
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS -O1)

# Catch2 2's one header costs ~1.2 s of every test source's compile. It is precompiled once, here,
# and every test executable reuses it; -Winvalid-pch turns a refused header (flags that differ) into
# an error, so a test that silently parses it again cannot creep in.
add_library(photon_catch_pch STATIC catch_pch.cpp)
target_link_libraries(photon_catch_pch PUBLIC Catch2::Catch2 PRIVATE photon::photon photon_warnings)
target_precompile_headers(photon_catch_pch PRIVATE <catch2/catch.hpp>)

set(PHOTON_SCENES_DIR ${PROJECT_SOURCE_DIR}/scenes)
set(PHOTON_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# photon_add_test(NAME SOURCES... [LIBS libs...]): a Catch2 executable over photon::photon, with
# warnings as errors, registered with ctest test by test.
function(photon_add_test name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE photon::photon photon_catch_main photon_warnings ${arg_LIBS})
  target_precompile_headers(${name} REUSE_FROM photon_catch_pch)
  target_compile_options(${name} PRIVATE -Winvalid-pch)
  # One translation unit a test executable: its sources instantiate the same tracers, checkers and
  # scenes, which are then compiled once (test_check's three sources: 31 s as one, 69 s apart).
  # A source's file-local helpers must not share a name with another's (or sit in a namespace of
  # the source's own).
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_compile_definitions(${name} PRIVATE
    PHOTON_SCENES_DIR="${PHOTON_SCENES_DIR}" PHOTON_TEST_DATA_DIR="${PHOTON_TEST_DATA_DIR}")
  # --warn NoTests: a test name that CMake mangles on its way to ctest (its lists split a name at
  # ';', and an unclosed '[' joins the next names to it) matches no test case and would pass having
  # run nothing (Catch2 2.13 exits 0 then); with it, that fails. So test names have neither.
  catch_discover_tests(${name} TEST_PREFIX "${name}/" EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir layout core math random scene trace store map io render examples conformance check)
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
