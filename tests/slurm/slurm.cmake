# Tests on a real one-node Slurm (tests/slurm/one_node_slurm.sh starts munged, slurmctld and
# slurmd as root in a temp folder and stops them). Label `slurm`; they skip (exit 77) with
# the reason where the daemons cannot start. One cluster at a time (RESOURCE_LOCK): the
# machine has 2 CPUs and each cluster claims them.
set(CABLELASH_SLURM_DIR ${CMAKE_CURRENT_SOURCE_DIR}/slurm)
set(CABLELASH_SLURM_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/slurm)

# cablelash_slurm_test(NAME [NO_CLUSTER] COMMAND args...): a labelled, bounded test.
function(cablelash_slurm_test name)
  cmake_parse_arguments(S "NO_CLUSTER" "" "COMMAND" ${ARGN})
  add_test(NAME slurm.${name} COMMAND ${S_COMMAND})
  set_tests_properties(slurm.${name} PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 120
    ENVIRONMENT "CABLELASH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CABLELASH_SHARED_DIR=${CABLELASH_SHARED_DIR}")
  if(NOT S_NO_CLUSTER)
    set_tests_properties(slurm.${name} PROPERTIES RESOURCE_LOCK one_node_slurm)
  endif()
endfunction()

# The harness: a four-task array and an afterok job run, and it cleans up after itself.
cablelash_slurm_test(harness_array_job COMMAND bash ${CABLELASH_SLURM_DIR}/array_job_test.sh
  ${CABLELASH_SLURM_SCRATCH}/harness_array_job)
# Where the daemons cannot start it says why and skips (77), or fails when told to.
set(expect bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/expect.sh)
cablelash_slurm_test(harness_skips_without_daemons NO_CLUSTER COMMAND ${expect}
  --scratch ${CABLELASH_SLURM_SCRATCH}/harness_skips_without_daemons --exit 77
  --stderr "one_node_slurm: SKIP: (missing munged slurmctld slurmd |needs root)"
  -- env PATH=/usr/bin:/bin bash ${CABLELASH_SLURM_DIR}/one_node_slurm.sh run true)
cablelash_slurm_test(harness_required_fails NO_CLUSTER COMMAND ${expect}
  --scratch ${CABLELASH_SLURM_SCRATCH}/harness_required_fails --exit 1
  --stderr "CABLELASH_REQUIRE_SLURM=1: failing instead of skipping"
  -- env PATH=/usr/bin:/bin CABLELASH_REQUIRE_SLURM=1 bash ${CABLELASH_SLURM_DIR}/one_node_slurm.sh run true)
