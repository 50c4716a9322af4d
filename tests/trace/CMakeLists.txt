photon_add_test(test_trace tracer_test.cpp storage_test.cpp walk_test.cpp)
photon_add_test(test_trace_parallel parallel_test.cpp emission_test.cpp sharing_test.cpp)
photon_add_test(test_trace_bsdf bsdf_test.cpp)
photon_add_test(test_trace_jensen jensen_test.cpp deposit_file_test.cpp)
