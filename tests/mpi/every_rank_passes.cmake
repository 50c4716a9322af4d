# A test program under mpirun: `mpirun -n RANKS PROGRAM ARGS` must exit 0, with no sanitizer
# report, and every rank r must print "rank r of RANKS: PASSED" (PASSED: the program's own words
# for success), so a rank that exited 0 without checking anything fails the test.
#   cmake -DMPIEXEC=... -DRANKS=n -DPROGRAM=... -DARGS="a;b" -DPASSED="..." -P every_rank_passes.cmake
include(${CMAKE_CURRENT_LIST_DIR}/mpirun.cmake)
execute_process(COMMAND ${mpirun_command} -n ${RANKS} ${PROGRAM} ${ARGS}
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
set(all "${output}\n${errors}")
if(all MATCHES "ERROR: [A-Za-z]+Sanitizer|runtime error:")
  message(FATAL_ERROR "a sanitizer reported:\n${all}")
endif()
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mpirun -n ${RANKS} ${PROGRAM} exited ${status}\n${all}")
endif()
require_every_rank("${all}" ${RANKS} ": ${PASSED}" "did not say '${PASSED}'")
message(STATUS "${RANKS} ranks: ${PASSED}")
