photon_add_test(test_trace tracer_test.cpp storage_test.cpp walk_test.cpp)
photon_add_test(test_trace_parallel parallel_test.cpp emission_test.cpp)
