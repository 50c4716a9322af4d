# Under mpirun (only where photon::mpi is): one process's output against R = 1, 2, 3 ranks
# (--oversubscribe; --allow-run-as-root as root), byte for byte, and a rank that fails.
# Under ASan, Open MPI's own leaks at exit are suppressed (lsan.supp), nothing of ours: Open MPI keeps
# its plugins loaded (mca_base_component_disable_dlclose) and LSan unwinds fully, so that every leak's
# stack names the library it came from.
add_executable(failing_rank failing_rank.cpp)
target_link_libraries(failing_rank PRIVATE photon::mpi photon_warnings)
target_include_directories(failing_rank PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_compile_definitions(failing_rank PRIVATE PHOTON_SCENES_DIR="${PHOTON_SCENES_DIR}")

set(mpi_test_environment
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0"
    "OMPI_MCA_mca_base_component_disable_dlclose=1"
    # CI machines are often containers without ptrace rights, where the shared-memory transport's
    # single-copy (CMA) reads fail: copy in and out instead (the same bytes, a little slower).
    "OMPI_MCA_btl_vader_single_copy_mechanism=none"
    # One machine: shared memory and self only (no TCP interfaces to probe on a CI machine).
    "OMPI_MCA_btl=self,vader")
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# photon_mpi_same(NAME RANKS PLAIN PARALLEL ARGS...): the same output files, byte for byte.
function(photon_mpi_same name ranks plain parallel)
  string(REPLACE ";" "\\;" args "${ARGN}")
  add_test(NAME mpi.${name}
           COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=${ranks} -DPLAIN=$<TARGET_FILE:${plain}>
                   -DPARALLEL=$<TARGET_FILE:${parallel}> -DWORK=${work}/${name} -DARGS=${args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/same_output.cmake)
  set_tests_properties(mpi.${name} PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
endfunction()

set(scenes ${PHOTON_SCENES_DIR})
if(TARGET photon-shoot-mpi)
  # keyed streams, photon files (text and PLY) and the three pictures; hybrid: 2 threads a rank
  foreach(ranks 1 2 3)
    photon_mpi_same(shoot.n${ranks} ${ranks} photon-shoot photon-shoot-mpi ${scenes}/glass-over-floor.txt
                    --streams keyed --threads 1 --caustic 20000 --global 20000 --format both --no-progress
                    --out @OUT@)
  endforeach()
  photon_mpi_same(shoot.n2.threads2 2 photon-shoot photon-shoot-mpi ${scenes}/airball.txt
                  --streams keyed --threads 2 --caustic 20000 --global 20000 --no-progress --out @OUT@)
  photon_mpi_same(shoot.jensen.n3 3 photon-shoot photon-shoot-mpi ${scenes}/cornell-glass.txt
                  --policy jensen --threads 1 --caustic 5000 --global 10000 --no-progress --out @OUT@)
endif()
if(TARGET photon-render-mpi)
  # the photon-map image (PFM and PNG bits), 64 x 48
  foreach(ranks 1 2 3)
    photon_mpi_same(render.n${ranks} ${ranks} photon-render photon-render-mpi ${scenes}/cornell-glass.txt
                    --method photon-map --width 64 --height 48 --caustic 10000 --global 20000 --spp 1 --gather 8
                    --threads 1 --no-progress --out @OUT@/render.pfm)
  endforeach()
  photon_mpi_same(render.n2.threads2 2 photon-render photon-render-mpi ${scenes}/cornell-glass.txt
                  --method photon-map --width 64 --height 48 --caustic 10000 --global 20000 --spp 2 --gather 4
                  --threads 2 --no-progress --out @OUT@/render.pfm)
  # the SPPM image (PFM and PNG bits), 64 x 48, 3 iterations of 10^4 photons: every iteration's
  # rows and photon batches shared (render/sppm_shard.hpp); hybrid and mirror-caustic on 2 threads
  foreach(ranks 1 2 3)
    photon_mpi_same(render.sppm.n${ranks} ${ranks} photon-render photon-render-mpi ${scenes}/cornell-glass.txt
                    --method sppm --width 64 --height 48 --iterations 3 --photons-per-iteration 10000 --radius 0.3
                    --threads 1 --no-progress --out @OUT@/sppm.pfm)
  endforeach()
  photon_mpi_same(render.sppm.n3.threads2 3 photon-render photon-render-mpi ${scenes}/mirror-caustic.txt
                  --method sppm --width 64 --height 48 --iterations 4 --photons-per-iteration 20000 --radius 0.15
                  --checkpoint 2 --seed 9 --threads 2 --no-progress --out @OUT@/sppm.pfm)
  # the rounds as MPI messages instead of through shared memory (PHOTON_MPI_ROUNDS, main_mpi.cpp):
  # the same bytes
  photon_mpi_same(render.sppm.n3.messages 3 photon-render photon-render-mpi ${scenes}/mirror-caustic.txt
                  --method sppm --width 64 --height 48 --iterations 3 --photons-per-iteration 20000 --radius 0.15
                  --checkpoint 2 --threads 1 --no-progress --out @OUT@/sppm.pfm)
  set_tests_properties(mpi.render.sppm.n3.messages PROPERTIES ENVIRONMENT "${mpi_test_environment};PHOTON_MPI_ROUNDS=messages")
  # a switch of main_mpi.cpp set to a value it does not know: exit 2 on every rank, naming the variable
  function(photon_mpi_refuses name variable value expected)
    add_test(NAME mpi.render.${name}
             COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=2 -DPROGRAM=$<TARGET_FILE:photon-render-mpi>
                     "-DMESSAGE=${variable}: expected ${expected}, got '${value}'" -DWORK=${work}/${name}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/every_rank_refuses.cmake)
    set_tests_properties(mpi.render.${name} PROPERTIES TIMEOUT 60 ENVIRONMENT "${mpi_test_environment};${variable}=${value}")
  endfunction()
  photon_mpi_refuses(rounds_unknown PHOTON_MPI_ROUNDS fast "shared or messages")
  photon_mpi_refuses(grid_unknown PHOTON_MPI_GRID shared "together or apart")
  # each rank its own grid although the ranks share memory (PHOTON_MPI_GRID=apart): the same bytes
  photon_mpi_same(render.sppm.n2.grid_apart 2 photon-render photon-render-mpi ${scenes}/mirror-caustic.txt
                  --method sppm --width 64 --height 48 --iterations 3 --photons-per-iteration 20000 --radius 0.15
                  --threads 1 --no-progress --out @OUT@/sppm.pfm)
  set_tests_properties(mpi.render.sppm.n2.grid_apart PROPERTIES ENVIRONMENT "${mpi_test_environment};PHOTON_MPI_GRID=apart")
  # batches of 333 photons handed out to 2 ranks (61 a 20,000-photon iteration, the last one short)
  photon_mpi_same(render.sppm.n2.batch 2 photon-render photon-render-mpi ${scenes}/mirror-caustic.txt
                  --method sppm --width 64 --height 48 --iterations 3 --photons-per-iteration 20000 --radius 0.15
                  --batch 333 --threads 1 --no-progress --out @OUT@/sppm.pfm)
endif()

# photon::mpi::sppm_rank_exchange (the library's SPPM exchange over a process_group): every rank's
# image, radii and counts after iterate_sharded and gather_state equal one process's; 1-3 ranks,
# and 2 ranks x 2 threads
add_executable(sppm_rank_exchange sppm_rank_exchange.cpp)
target_link_libraries(sppm_rank_exchange PRIVATE photon::mpi photon_warnings)
target_compile_definitions(sppm_rank_exchange PRIVATE PHOTON_SCENES_DIR="${PHOTON_SCENES_DIR}")
foreach(case n1:1:1 n2:2:1 n3:3:1 n2.threads2:2:2)
  string(REPLACE ":" ";" case ${case})
  list(GET case 0 name)
  list(GET case 1 ranks)
  list(GET case 2 threads)
  add_test(NAME mpi.sppm_exchange.${name}
           COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=${ranks} -DPROGRAM=$<TARGET_FILE:sppm_rank_exchange>
                   -DARGS=${threads} "-DPASSED=image, radii and counts equal one process's"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/every_rank_passes.cmake)
  set_tests_properties(mpi.sppm_exchange.${name} PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
endforeach()

# failing_rank: a failure at each point, on a middle rank (and rank 0 for the write), of 3
function(photon_mpi_fails name ranks phase bad message)
  add_test(NAME mpi.fails.${name}
           COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=${ranks} -DPROGRAM=$<TARGET_FILE:failing_rank>
                   -DPHASE=${phase} -DBAD=${bad} -DMESSAGE=${message} -DWORK=${work}/fails.${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/rank_fails.cmake)
  set_tests_properties(mpi.fails.${name} PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
endfunction()
photon_mpi_fails(none 3 none 0 "")
photon_mpi_fails(start 3 start 1 "injected failure at the start")
photon_mpi_fails(pass 3 pass 1 "injected failure inside a photon path")
photon_mpi_fails(pass.last 2 pass 1 "injected failure inside a photon path")
photon_mpi_fails(after_pass 3 after-pass 2 "injected failure after the pass")
# The same with the records gathered to rank 0 alone (photon-shoot-mpi's sharing).
photon_mpi_fails(none.root 3 none-root 0 "")
photon_mpi_fails(pass.root 3 pass-root 1 "injected failure inside a photon path")
photon_mpi_fails(pass.root.rank0 2 pass-root 0 "injected failure inside a photon path")
photon_mpi_fails(write 3 write 0 "injected failure in the write")
# SPPM with the batches handed out: a rank fails while the others go on drawing tickets (rank 0,
# whose memory holds the counter, and a middle rank)
foreach(bad 0 1)
  add_test(NAME mpi.fails.sppm_draw.rank${bad}
           COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=3 -DPROGRAM=$<TARGET_FILE:sppm_rank_exchange>
                   -DPHASE=draw -DBAD=${bad} "-DMESSAGE=injected failure while drawing batches"
                   -DWORK=${work}/fails.sppm_draw.rank${bad} -P ${CMAKE_CURRENT_SOURCE_DIR}/rank_fails.cmake)
  set_tests_properties(mpi.fails.sppm_draw.rank${bad} PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
endforeach()
# SPPM with the rounds as messages: rank 1 fails decoding a camera part while the others go on into
# the photons; they must meet its failure in the photon round. With the team (on one machine): rank
# 1 fails before the team's sync of its visible points while the others wait in it.
add_test(NAME mpi.fails.sppm_camera.rank1
         COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=3 -DPROGRAM=$<TARGET_FILE:sppm_rank_exchange>
                 -DPHASE=camera -DBAD=1 "-DMESSAGE=sppm: malformed camera part 2: ends early"
                 -DWORK=${work}/fails.sppm_camera.rank1 -P ${CMAKE_CURRENT_SOURCE_DIR}/rank_fails.cmake)
set_tests_properties(mpi.fails.sppm_camera.rank1 PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
add_test(NAME mpi.fails.sppm_team.rank1
         COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=3 -DPROGRAM=$<TARGET_FILE:sppm_rank_exchange>
                 -DPHASE=team -DBAD=1 "-DMESSAGE=injected failure before the team's sync"
                 -DWORK=${work}/fails.sppm_team.rank1 -P ${CMAKE_CURRENT_SOURCE_DIR}/rank_fails.cmake)
set_tests_properties(mpi.fails.sppm_team.rank1 PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
if(PHOTON_SANITIZE) # the suppressions hide Open MPI's leaks, not ours
  photon_mpi_fails(leak_reported 2 leak 1 "")
endif()

# photon::mpi::shared_rounds (the rounds through shared memory on one machine): every round's parts
# equal MPI_Allgatherv's, through growth, empty parts and a failed round; 1-3 ranks
add_executable(shared_rounds shared_rounds.cpp)
target_link_libraries(shared_rounds PRIVATE photon::mpi photon_warnings)
foreach(ranks 1 2 3)
  add_test(NAME mpi.shared_rounds.n${ranks}
           COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=${ranks} -DPROGRAM=$<TARGET_FILE:shared_rounds>
                   "-DPASSED=shared rounds equal MPI_Allgatherv's" -P ${CMAKE_CURRENT_SOURCE_DIR}/every_rank_passes.cmake)
  set_tests_properties(mpi.shared_rounds.n${ranks} PROPERTIES TIMEOUT 120 ENVIRONMENT "${mpi_test_environment}")
endforeach()
