# tools/cluster: the job scripts tools/cluster/submit writes (--dry-run, no Slurm needed), and a
# real single-node Slurm cluster started by the test (root only; skipped with the reason otherwise).
add_test(NAME cluster_submit COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/submit_test.py)
set_tests_properties(cluster_submit PROPERTIES LABELS integration TIMEOUT 120)

add_test(NAME cluster_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cluster_slurm PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "PUSHGRASP_BUILD_DIR=${CMAKE_BINARY_DIR}")
