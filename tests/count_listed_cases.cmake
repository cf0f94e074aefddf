# cmake -DBINARY=zsm_AREA_tests -DCASES=N -P count_listed_cases.cmake: fails unless the GoogleTest
# binary lists exactly N cases (the number tests/CMakeLists.txt registered through its suites).
execute_process(COMMAND ${BINARY} --gtest_list_tests OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${BINARY} --gtest_list_tests failed (${rc})")
endif()
string(REGEX MATCHALL "\n  [A-Za-z0-9_]+" cases "\n${listing}")
list(LENGTH cases listed)
if(NOT listed EQUAL CASES)
  message(FATAL_ERROR "${BINARY} lists ${listed} cases but the suites registered with ctest hold ${CASES}: "
                      "a TEST or TEST_F that does not start its line is never run by ctest")
endif()
