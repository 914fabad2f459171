# MPI tests: every tests/mpi/test_*.cpp is one GoogleTest executable with an MPI main, run under
# mpirun at 1, 2 and 4 ranks (--oversubscribe: this machine has 2 cores), labelled "mpi".
file(GLOB _mpi CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_library(csph_mpi_main STATIC mpi_main.cpp)
target_link_libraries(csph_mpi_main PUBLIC csph_simulation GTest::gtest)
add_custom_target(csph_mpi_tests)
foreach(src ${_mpi})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE csph_mpi_main)
  target_compile_definitions(${name} PRIVATE CSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(csph_mpi_tests ${name})
  foreach(n 1 2 4)
    add_test(NAME ${name}_np${n}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${n}
                     $<TARGET_FILE:${name}>)
    set_tests_properties(${name}_np${n} PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS ${n}
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMPI_MCA_mpi_yield_when_idle=1")
  endforeach()
endforeach()
