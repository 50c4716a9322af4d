# The mpirun line of the tests: --oversubscribe (more ranks than cores), and --allow-run-as-root
# when run as root (CI is). Sets mpirun_command, and defines require_every_rank.
execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
set(mpirun_command ${MPIEXEC} --oversubscribe)
if(uid STREQUAL "0")
  list(APPEND mpirun_command --allow-run-as-root)
endif()

# require_every_rank(OUTPUT RANKS SUFFIX WHAT): fails, saying that rank r WHAT, unless OUTPUT holds
# "rank r of RANKS" followed by SUFFIX for every rank r.
function(require_every_rank output ranks suffix what)
  math(EXPR last "${ranks} - 1")
  foreach(r RANGE ${last})
    string(FIND "${output}" "rank ${r} of ${ranks}${suffix}" at)
    if(at LESS 0)
      message(FATAL_ERROR "rank ${r} of ${ranks} ${what}\n${output}")
    endif()
  endforeach()
endfunction()
