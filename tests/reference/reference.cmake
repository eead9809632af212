# The richer-model study's reference on the catheter logs (issue 25; docs/models.md "What the
# LSTM captures that the PI misses"): numpy/scipy, independent of the tool, checking the joint
# PI's and rate PI's leave-one-log-out figures against `validate --leave-one-out` and the PI
# with input creep against its documented figures. Skipped (77) without numpy/scipy or the
# shared logs.
# The Python with numpy and scipy that tests/e2e/joint.cmake found (included before this).
set(reference_python ${joint_python})
add_test(NAME reference.richer_pi
  COMMAND ${reference_python} ${CMAKE_CURRENT_SOURCE_DIR}/reference/richer_pi_reference.py $<TARGET_FILE:cablelash>
          ${CABLELASH_SHARED_DIR} ${CABLELASH_E2E_SCRATCH}/richer_pi_reference)
# 81 s in the main lane of the lead's .ci/run (145 s under the sanitizers), over the 60 s a
# main-lane test may take: in the deep lane (.ci/run, Release build only).
set_tests_properties(reference.richer_pi PROPERTIES TIMEOUT 600 LABELS "shared-data;deep;slow" SKIP_RETURN_CODE 77)
