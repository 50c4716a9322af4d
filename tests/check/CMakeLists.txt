# photon-check's tests: its logic driven as a library (photon_check_core), the mistakes of public
# implementations simulated (mistakes.hpp), and the executable's exit codes. No CGAL here: the
# exact test is compiled once, in tools/photon-check/surfaces.cpp.
if(NOT TARGET photon_check_core)
  return()
endif()
photon_add_test(test_check check_test.cpp cli_test.cpp combination_test.cpp LIBS photon_check_core)
add_dependencies(test_check photon-check)
target_compile_definitions(test_check PRIVATE PHOTON_CHECK_EXE="$<TARGET_FILE:photon-check>")
