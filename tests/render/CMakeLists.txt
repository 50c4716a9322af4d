photon_add_test(test_render film_test.cpp photon_map_test.cpp sppm_test.cpp)
