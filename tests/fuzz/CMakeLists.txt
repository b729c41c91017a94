# The request fuzzer: only in a clang build configured with -DVSPLAN_FUZZ=ON
# (deploy/run-fuzz.sh), where every target is compiled with ASan + UBSan.
add_executable(vsplan_request_fuzzer request_fuzzer.cc)
target_link_libraries(vsplan_request_fuzzer PRIVATE vsplan::api vsplan::core vsplan_warnings)
target_link_options(vsplan_request_fuzzer PRIVATE -fsanitize=fuzzer)
