photon_add_test(test_render film_test.cpp photon_map_test.cpp light_trace_test.cpp convergence_test.cpp)
