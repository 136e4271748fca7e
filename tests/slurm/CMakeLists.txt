# scripts/slurm/lipbench-slurm and scripts/compare-runs.py, run as programs (bash, python3).

# The job scripts it generates (--dry-run), its refusals, the shard script's SIGTERM handling
# run without a scheduler, and compare-runs.py on equal and differing runs.
add_test(NAME slurm_script_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_script_test.sh $<TARGET_FILE:lipbench>
          ${PROJECT_SOURCE_DIR})
# 600 s: under the sanitizers every lipbench it starts (46 trials in all) runs several times slower.
set_tests_properties(slurm_script_test PROPERTIES LABELS unit TIMEOUT 600)
add_dependencies(unit_tests lipbench)

# A one-node Slurm (munged, slurmctld, slurmd started by the test) runs a sharded run with one
# shard interrupted and requeued; the merged run must equal the unsharded one. Skipped (77) with
# the reason when Slurm cannot run here.
add_test(NAME slurm_cluster_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:lipbench>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster_test PROPERTIES LABELS slow TIMEOUT 300 SKIP_RETURN_CODE 77)
