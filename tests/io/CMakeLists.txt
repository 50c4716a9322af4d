photon_add_test(test_io io_test.cpp)
