# End-to-end tests: the real quadify-server on a free loopback port, driven by the real quadify binary.
# Each case starts its own server (--listen 127.0.0.1:0), reads the bound port it prints, and kills it at the end.
find_program(BASH_PROGRAM bash REQUIRED)
find_program(PYTHON3_PROGRAM python3 REQUIRED)

set(e2e_cases
  convert_fixture
  convert_area_all_quad
  convert_analytic_fields
  convert_samples
  bad_file
  bad_samples_file
  bad_field_spec
  bad_usage
  invalid_mesh
  index_out_of_range
  pairing_strategies
  server_down
  timeout_tiny
  health
  huge_pages_by_default
  sigterm_drains
  sigterm_drains_in_flight
  sigterm_idle_connection
  sigterm_stalled_request
  tls_and_tokens
  tls_bad_files
  many_faults
  metrics_command
  metrics_degenerate_quads
  metrics_boundary_matches_convert
  metrics_elements_csv
  bench_mix
  surfaces
  attached_fields
  metrics_surface
  tensor_vs_samples
)
foreach(case ${e2e_cases})
  add_test(NAME e2e.${case}
    COMMAND ${BASH_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${case}
      $<TARGET_FILE:quadify-server> $<TARGET_FILE:quadify> ${PROJECT_SOURCE_DIR}/tests/data
      ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(e2e.${case} PROPERTIES TIMEOUT 120 ENVIRONMENT "PYTHON3=${PYTHON3_PROGRAM}")
endforeach()
# Five surfaces × two fields × three variants, each checked by brute-force closest points: about a minute alone.
set_tests_properties(e2e.surfaces PROPERTIES TIMEOUT 300)

# The client library's unit tests live in tests/client (the client module's mirror).
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../client ${CMAKE_CURRENT_BINARY_DIR}/../client)

# Python end-to-end tests (Debian's /usr/bin/python3; tests/e2e/servers.py starts and always stops the servers).
set(QUADIFY_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for the end-to-end scripts (Debian's)")
foreach(case report_and_outputs progress_on_terminal usage_and_unreachable tls_and_token)
  add_test(NAME e2e.batch.${case}
    COMMAND ${QUADIFY_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.py ${case}
      $<TARGET_FILE:quadify-server> $<TARGET_FILE:quadify> ${PROJECT_SOURCE_DIR}/tests/data
      ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(e2e.batch.${case} PROPERTIES TIMEOUT 120)
endforeach()
foreach(case spread kill)
  add_test(NAME e2e.replicas.${case}
    COMMAND ${QUADIFY_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replicas_kill_test.py ${case}
      $<TARGET_FILE:quadify-server> $<TARGET_FILE:quadify> ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(e2e.replicas.${case} PROPERTIES TIMEOUT 180)
endforeach()

# The deployment manifests run the real server too (tests/deploy, the deploy/ folder's mirror).
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../deploy ${CMAKE_CURRENT_BINARY_DIR}/../deploy)

# Admission control under a small burst (bench/admission_burst.py at full size is the figure in docs/RELIABILITY.md):
# every request succeeds or is refused RESOURCE_EXHAUSTED, and the peak memory stays within the budget.
add_test(NAME e2e.admission_burst
  COMMAND ${QUADIFY_TEST_PYTHON} ${PROJECT_SOURCE_DIR}/bench/admission_burst.py $<TARGET_FILE:quadify-server>
    --requests 24 --grid 60 --threads 1 --max-queue 2 --no-unbounded --refusal-ms 0)
set_tests_properties(e2e.admission_burst PROPERTIES TIMEOUT 120)
