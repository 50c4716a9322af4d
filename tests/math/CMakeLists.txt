photon_add_test(test_math intersect_test.cpp optics_test.cpp)
