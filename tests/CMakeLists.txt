find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: every tests/unit/test_*.cpp is one executable labelled "unit".
file(GLOB _unit CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_custom_target(csph_unit_tests)
foreach(src ${_unit})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE csph_simulation GTest::gtest_main)
  add_dependencies(csph_unit_tests ${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()

# Verification tests: scripts run the csph binary on decks and compare with analytic results.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
add_subdirectory(integration)
add_subdirectory(mpi)
