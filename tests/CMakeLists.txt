# Unit tests: every tests/unit/test_*.cpp goes into one Catch2 binary; each
# TEST_CASE becomes its own ctest entry.
find_package(Catch2 2 REQUIRED)
include(Catch)

file(GLOB CSPH_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_executable(csph_tests unit/catch_main.cpp ${CSPH_UNIT_TESTS})
target_link_libraries(csph_tests PRIVATE csph_core Catch2::Catch2)
catch_discover_tests(csph_tests PROPERTIES LABELS unit)

# Integration tests: run the real program on a scene and check its output with
# Debian's python3 (numpy, h5py). Each tests/integration/*.py is one ctest entry;
# a first-line comment "# labels: a;b" sets its labels, "# timeout: N" its limit.
# Exit code 77 means skipped (the test prints a SKIP line saying why).
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB CSPH_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_*.py)
foreach(script ${CSPH_INTEGRATION_TESTS})
  get_filename_component(name ${script} NAME_WE)
  file(STRINGS ${script} label_line REGEX "^# labels: " LIMIT_COUNT 1)
  file(STRINGS ${script} timeout_line REGEX "^# timeout: " LIMIT_COUNT 1)
  string(REGEX REPLACE "^# labels: " "" labels "${label_line}")
  string(REGEX REPLACE "^# timeout: " "" timeout "${timeout_line}")
  if(NOT labels)
    set(labels integration)
  endif()
  if(NOT timeout)
    set(timeout 300)
  endif()
  add_test(NAME ${name} COMMAND ${DEBIAN_PYTHON3} ${script}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout} SKIP_RETURN_CODE 77
    ENVIRONMENT "CSPH_BIN=$<TARGET_FILE:csph>;CSPH_SOURCE=${CMAKE_SOURCE_DIR};CSPH_WORK=${CMAKE_BINARY_DIR}/test-output;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
