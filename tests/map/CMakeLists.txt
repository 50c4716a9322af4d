photon_add_test(test_map kd_tree_test.cpp estimate_test.cpp)
