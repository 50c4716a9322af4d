# The mpirun line of the tests: --oversubscribe (more ranks than cores), and --allow-run-as-root
# when run as root (CI is). Sets mpirun_command.
execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
set(mpirun_command ${MPIEXEC} --oversubscribe)
if(uid STREQUAL "0")
  list(APPEND mpirun_command --allow-run-as-root)
endif()
