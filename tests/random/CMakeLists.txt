photon_add_test(test_random random_test.cpp)
