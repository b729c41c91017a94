# Robustness tests: tests/robustness/robustness_test.py starts the real
# vsplan-server on 127.0.0.1 and attacks it as a hostile client would
# (slow and idle connections, oversized bodies and heads, SIGTERM under load,
# killed workers, a wrk soak), one CTest test per attack, each checking its
# figure. The figures are recorded in tests/bench/RESULTS.md. Label
# "robustness"; the soak also "soak". They run one at a time (RUN_SERIAL):
# their figures are timings on a shared machine.
vsplan_python_server_tests("robustness tests" vsplan_robustness_ok)
if(NOT vsplan_robustness_ok)
  return()
endif()

# CTest's soak is short; tests/bench/RESULTS.md records a longer run
# (VSPLAN_SOAK_SECONDS or --soak-seconds by hand).
set(VSPLAN_ROBUSTNESS_SOAK_SECONDS 90 CACHE STRING "Length of the CTest robustness soak (seconds)")

set(vsplan_robustness_timeouts
  slow_clients 180 bodies 120 cheap_requests 240 sigterm 120 finite_inputs 600
  dead_workers 120 memory 180 protocol 120)
while(vsplan_robustness_timeouts)
  list(POP_FRONT vsplan_robustness_timeouts name timeout)
  add_test(NAME robustness_${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.py
            --server $<TARGET_FILE:vsplan-server> --cli $<TARGET_FILE:vsplan>
            --scenarios ${PROJECT_SOURCE_DIR}/tests/data/scenarios ${name})
  set_tests_properties(robustness_${name} PROPERTIES TIMEOUT ${timeout} LABELS "robustness" RUN_SERIAL TRUE)
endwhile()

find_program(VSPLAN_WRK wrk)
if(NOT VSPLAN_WRK)
  # Registered anyway: a soak that cannot run is a failure to see.
  message(WARNING "robustness tests: wrk not found; test 'robustness_soak' will fail until it is installed")
endif()
math(EXPR vsplan_soak_timeout "${VSPLAN_ROBUSTNESS_SOAK_SECONDS} + 180")
math(EXPR vsplan_soak_warmup "${VSPLAN_ROBUSTNESS_SOAK_SECONDS} / 3")
add_test(NAME robustness_soak
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.py
          --server $<TARGET_FILE:vsplan-server> --cli $<TARGET_FILE:vsplan>
          --scenarios ${PROJECT_SOURCE_DIR}/tests/data/scenarios
          --soak-seconds ${VSPLAN_ROBUSTNESS_SOAK_SECONDS} --soak-warmup-seconds ${vsplan_soak_warmup} soak)
set_tests_properties(robustness_soak PROPERTIES TIMEOUT ${vsplan_soak_timeout} LABELS "robustness;soak" RUN_SERIAL TRUE)
