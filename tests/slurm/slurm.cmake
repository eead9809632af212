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
cablelash_slurm_test(harness_start_stop COMMAND bash ${CABLELASH_SLURM_DIR}/start_stop_test.sh
  ${CABLELASH_SLURM_SCRATCH}/harness_start_stop)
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

# The scripts' usage errors: one line naming the flag and value, exit 2, nothing submitted.
foreach(script slurm-sweep parallel-sweep)
  cablelash_slurm_test(${script}_bad_shards NO_CLUSTER COMMAND ${expect}
    --scratch ${CABLELASH_SLURM_SCRATCH}/${script}_bad_shards --exit 2
    --stderr "^${script}: --shards must be a positive whole number, got '0'$" --no-file shards
    -- bash ${PROJECT_SOURCE_DIR}/scripts/${script} --shards 0 -- --zeta 1:1:1)
  cablelash_slurm_test(${script}_refuses_output_flag NO_CLUSTER COMMAND ${expect}
    --scratch ${CABLELASH_SLURM_SCRATCH}/${script}_refuses_output_flag --exit 2
    --stderr "^${script}: sweep flag '-o' is set by ${script} \\(use --out-dir"
    -- bash ${PROJECT_SOURCE_DIR}/scripts/${script} -- --zeta 1:1:1 -o mine.csv)
  cablelash_slurm_test(${script}_needs_sweep_flags NO_CLUSTER COMMAND ${expect}
    --scratch ${CABLELASH_SLURM_SCRATCH}/${script}_needs_sweep_flags --exit 2
    --stderr "^${script}: no sweep flags after --"
    -- bash ${PROJECT_SOURCE_DIR}/scripts/${script} --shards 2)
endforeach()
cablelash_slurm_test(parallel-sweep_bad_runner NO_CLUSTER COMMAND ${expect}
  --scratch ${CABLELASH_SLURM_SCRATCH}/parallel-sweep_bad_runner --exit 2
  --stderr "^parallel-sweep: --runner must be auto, parallel or xargs, got 'gnu'$"
  -- bash ${PROJECT_SOURCE_DIR}/scripts/parallel-sweep --runner gnu -- --zeta 1:1:1)

# A sharded sweep (3 x 3 grid + 3 baselines on the backlash plant, 2 s trajectory) merges
# into the unsharded sweep's bytes: on the one-node Slurm through scripts/slurm-sweep (and
# a plain array job leaning on the sweep's SLURM_ARRAY_* default), and on this machine
# through scripts/parallel-sweep with GNU parallel and with xargs.
foreach(mode slurm slurm-failing parallel xargs)
  set(lock NO_CLUSTER)
  if(mode MATCHES "^slurm")
    set(lock)
  endif()
  cablelash_slurm_test(sharded_sweep_${mode} ${lock} COMMAND bash ${CABLELASH_SLURM_DIR}/sharded_sweep_test.sh
    ${mode} $<TARGET_FILE:cablelash> ${PROJECT_SOURCE_DIR} ${CABLELASH_SLURM_SCRATCH}/sharded_sweep_${mode})
endforeach()

# --dry-run prints the job scripts (the array, the merge with every shard by name and the
# summary's objective) and creates nothing; no Slurm needed.
set(dry_run_command bash ${PROJECT_SOURCE_DIR}/scripts/slurm-sweep --dry-run --shards 3 --out-dir out
  --cablelash $<TARGET_FILE:cablelash> -- --params p.json --zeta 0.5:2:3 --objective rms)
cablelash_slurm_test(slurm-sweep_dry_run_array NO_CLUSTER COMMAND ${expect}
  --scratch ${CABLELASH_SLURM_SCRATCH}/slurm-sweep_dry_run_array --exit 0
  --stdout "^#SBATCH --array=0-2$" --no-file out -- ${dry_run_command})
cablelash_slurm_test(slurm-sweep_dry_run_merge NO_CLUSTER COMMAND ${expect}
  --scratch ${CABLELASH_SLURM_SCRATCH}/slurm-sweep_dry_run_merge --exit 0
  --stdout "^exec .*cablelash merge [^ ]*/out/shards/shard-0\\.csv [^ ]*/out/shards/shard-1\\.csv [^ ]*/out/shards/shard-2\\.csv -o [^ ]*/out/sweep\\.csv --summary [^ ]*/out/sweep\\.json --objective rms$"
  --no-file out -- ${dry_run_command})
foreach(script slurm-sweep parallel-sweep)
  cablelash_slurm_test(${script}_missing_cablelash NO_CLUSTER COMMAND ${expect}
    --scratch ${CABLELASH_SLURM_SCRATCH}/${script}_missing_cablelash --exit 66
    --stderr "^${script}: cablelash executable '/no/such/cablelash' not found or not executable"
    -- bash ${PROJECT_SOURCE_DIR}/scripts/${script} --cablelash /no/such/cablelash -- --zeta 1:1:1)
endforeach()
