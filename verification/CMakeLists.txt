# Unit tests (GoogleTest) and verification cases. ctest labels: unit (always part of the quick
# tier), verification + quick or nightly.
add_executable(seep_unit_tests
  unit/test_kernels.cpp
  unit/test_neighbor_search.cpp
  unit/test_sph_operators.cpp
  unit/test_corrected_operators.cpp
  unit/test_ppe.cpp
  unit/test_amg_vcycle.cpp
  unit/test_scene.cpp
  unit/test_porous_media.cpp
  unit/test_run_file.cpp
  unit/test_thread_determinism.cpp
  unit/test_artificial_viscosity.cpp
  unit/test_wall_contact.cpp
  unit/test_wall_mirror.cpp
  unit/test_body_force.cpp
  unit/test_time_scheme.cpp
  unit/test_flume.cpp
  unit/test_piping_criteria.cpp
  unit/test_shifting.cpp
  unit/test_checkpoint.cpp
  unit/test_divergence_checks.cpp
  unit/test_scene_fuzz_regressions.cpp
)
target_link_libraries(seep_unit_tests PRIVATE seep seep_warnings HDF5::HDF5 GTest::gtest GTest::gtest_main)
# The solver's own parts that no public header names (the AMG cycle) are tested directly.
target_include_directories(seep_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_compile_definitions(seep_unit_tests PRIVATE
  SEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SEEP_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output")
include(GoogleTest)
# Unit tests run many at a time under ctest -j: one OpenMP thread each, or spinning threads
# fight over the cores.
gtest_discover_tests(seep_unit_tests PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60)

# The run file written by the RunFile unit test must open in h5py and its XDMF must parse.
add_test(NAME unit.run_file_opens_in_h5py
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/unit/check_run_file.py
                 ${CMAKE_BINARY_DIR}/test_output/run_file_sample.h5)
set_tests_properties(unit.run_file_opens_in_h5py PROPERTIES LABELS "unit;quick"
                     FIXTURES_REQUIRED run_file_sample)
add_test(NAME unit.run_file_sample_writer
         COMMAND seep_unit_tests --gtest_filter=RunFile.WritesSampleForPythonCheck)
set_tests_properties(unit.run_file_sample_writer PROPERTIES FIXTURES_SETUP run_file_sample
                     LABELS "unit;quick")

add_subdirectory(hydrostatic)

add_test(NAME unit.cli
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
                 $<TARGET_FILE:seepsph> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(unit.cli PROPERTIES LABELS "unit;quick")
add_subdirectory(porous)
add_subdirectory(periodic_flow)
add_subdirectory(operators)
add_subdirectory(stability)
add_subdirectory(free_surface)
add_subdirectory(fuzz)
