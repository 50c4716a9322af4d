photon_add_test(test_io io_test.cpp output_folder_test.cpp)
