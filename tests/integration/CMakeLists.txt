# Integration tests of the run driver (csph run/restart, signals, failures, bad input, outputs)
# and of csph analyze:
# Python scripts that run the csph binary on the tiny decks in decks/ (design.md sections 4, 6).
# A script exits 77 (skipped) when h5py/numpy are missing.
if(EXISTS /usr/bin/python3)
  set(CSPH_IT_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(CSPH_IT_PYTHON ${Python3_EXECUTABLE})
endif()

function(csph_integration_test name label timeout)
  add_test(NAME integration_${name}
           COMMAND ${CSPH_IT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
                   --csph $<TARGET_FILE:csph>
                   --decks ${CMAKE_CURRENT_SOURCE_DIR}/decks
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  # Passive OpenMP waiting keeps 2-thread runs fast when ctest runs tests side by side.
  set_tests_properties(integration_${name} PROPERTIES
                       LABELS ${label} TIMEOUT ${timeout} SKIP_RETURN_CODE 77
                       ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;PYTHONDONTWRITEBYTECODE=1")
endfunction()

# The sanitizer pass of scripts/test.sh builds csph_unit_tests and runs the "unit" label: build
# csph with it, so that these tests run the sanitized binary there.
add_dependencies(csph_unit_tests csph)

csph_integration_test(analyze unit 300)
csph_integration_test(bad_input unit 120)
csph_integration_test(failure unit 120)
csph_integration_test(io_failure unit 120)
# Fault injection for io_failure: write/pwrite/fsync of chosen files fail with EIO (LD_PRELOAD).
add_library(csph_fault_shim MODULE fault_shim.cpp)
target_link_libraries(csph_fault_shim PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(csph_unit_tests csph_fault_shim)
set_property(TEST integration_io_failure APPEND PROPERTY ENVIRONMENT
             "CSPH_FAULT_SHIM=$<TARGET_FILE:csph_fault_shim>")
csph_integration_test(outputs unit 120)
csph_integration_test(restart unit 300)
csph_integration_test(restart_solid unit 300)
csph_integration_test(restart_damaged unit 300)
csph_integration_test(volume_consistency unit 300)
csph_integration_test(adaptive_h unit 300)
csph_integration_test(signal unit 300)
csph_integration_test(sweep unit 120)
csph_integration_test(deck_corpus unit 120)
csph_integration_test(run_dir unit 600)
csph_integration_test(kill9 unit 600)
csph_integration_test(reliability unit 300)
set_property(TEST integration_reliability APPEND PROPERTY ENVIRONMENT
             "CSPH_FAULT_SHIM=$<TARGET_FILE:csph_fault_shim>")
csph_integration_test(mpi_restart mpi 600)
set_property(TEST integration_mpi_restart APPEND PROPERTY ENVIRONMENT
             "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
