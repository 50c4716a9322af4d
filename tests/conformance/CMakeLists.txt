# Statistical conformance (tests/conformance) and numerical extremes: no CGAL here.
photon_add_test(test_conformance
  chi_square_helper_test.cpp directions_test.cpp roulette_test.cpp caustic_focus_test.cpp)
target_include_directories(test_conformance PRIVATE ${PROJECT_SOURCE_DIR}/tests)

photon_add_test(test_extremes extremes_test.cpp)
target_include_directories(test_extremes PRIVATE ${PROJECT_SOURCE_DIR}/tests)
