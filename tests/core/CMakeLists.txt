photon_add_test(test_core thread_pool_test.cpp)
