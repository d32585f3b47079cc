# The independent reference solver for steady Forchheimer seepage (README.md here): the library
# seep_reference, the CLI seep_seepage_reference, their tests and the Kasama-type mound case.
# Builds inside the seepsph tree (validation/CMakeLists.txt adds it) or on its own, from a
# wrapper project that puts seepsph's cmake/ on CMAKE_MODULE_PATH (for FindCHOLMOD, GitCommit).
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
if(NOT TARGET SuiteSparse::CHOLMOD)
  find_package(CHOLMOD REQUIRED)
endif()
if(NOT TARGET tomlplusplus::tomlplusplus)
  find_package(tomlplusplus REQUIRED)
endif()
if(NOT TARGET CLI11::CLI11)
  find_package(CLI11 REQUIRED)
endif()
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)
endif()
if(NOT TARGET GTest::gtest)
  find_package(GTest REQUIRED)
endif()

if(TARGET seep_warnings)
  set(reference_warnings seep_warnings)
else()
  option(SEEP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
  add_library(seep_reference_warnings INTERFACE)
  target_compile_options(seep_reference_warnings INTERFACE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${SEEP_WARNINGS_AS_ERRORS}>:-Werror>)
  set(reference_warnings seep_reference_warnings)
endif()
if(NOT DEFINED SEEP_RESULTS_DIR)
  set(SEEP_RESULTS_DIR ${CMAKE_BINARY_DIR}/results CACHE PATH "Where cases append metric records")
endif()
include(GitCommit)
get_filename_component(seep_reference_repo ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

add_library(seep_reference
  src/forchheimer_law.cpp
  src/seepage_problem.cpp
  src/triangulation.cpp
  src/cvfe_solver.cpp
  src/grid_convergence.cpp
  src/convergence_study.cpp
  src/problem_file.cpp
  src/study_records.cpp
)
target_include_directories(seep_reference PUBLIC include)
target_link_libraries(seep_reference
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${reference_warnings} SuiteSparse::CHOLMOD tomlplusplus::tomlplusplus)
seep_git_commit_source(seep_reference seep::reference)

add_executable(seep_seepage_reference app/seepage_reference.cpp)
target_link_libraries(seep_seepage_reference PRIVATE seep_reference ${reference_warnings}
                      CLI11::CLI11)

# Tests: unit (fast: laws, GCI arithmetic, grids, exact linear solutions) and verification
# (convergence orders on manufactured solutions).
include(GoogleTest)
add_executable(seep_reference_unit_tests
  tests/test_forchheimer_law.cpp
  tests/test_grid_convergence.cpp
  tests/test_triangulation.cpp
  tests/test_columns.cpp
  tests/test_problem_file.cpp
)
target_link_libraries(seep_reference_unit_tests PRIVATE seep_reference ${reference_warnings}
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(seep_reference_unit_tests PRIVATE
                           SEEP_REFERENCE_SCENES="${seep_reference_repo}/scenes/reference")
gtest_discover_tests(seep_reference_unit_tests TEST_PREFIX reference. PROPERTIES LABELS unit
                     ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)

# One ctest entry for the convergence program (about 10 s): gtest_discover_tests cannot pass
# a list of two labels through its PROPERTIES.
add_executable(seep_reference_convergence_tests tests/test_manufactured_convergence.cpp)
target_link_libraries(seep_reference_convergence_tests PRIVATE seep_reference
                      ${reference_warnings} GTest::gtest GTest::gtest_main)
# Asserts its orders itself (GoogleTest) and writes no metric records: a unit test.
add_test(NAME unit.reference_manufactured_convergence
         COMMAND seep_reference_convergence_tests)
# CHOLMOD runs on OpenMP and OpenBLAS threads; one each keeps parallel ctest jobs off each
# other (and is faster at these sizes).
set(reference_single_thread "OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
set_tests_properties(unit.reference_manufactured_convergence PROPERTIES
                     LABELS "unit" TIMEOUT 300
                     ENVIRONMENT "${reference_single_thread}")

# The Kasama-type mound (shared/docs/kasama-type-scene.md) at the two extreme head differences:
# gauge heads and gradients with their GCI, appended as metric records (suite validation).
foreach(dh 0.040 0.145)
  # Named <suite>.<case>.<variant>: the records' case is kasama_reference.
  add_test(NAME validation.kasama_reference.dh${dh}
           COMMAND seep_seepage_reference ${seep_reference_repo}/scenes/reference/kasama_reference.toml
                   --head sea=${dh} --variant dh=${dh}
                   --output ${CMAKE_CURRENT_BINARY_DIR}/kasama_reference_dh${dh}.json
                   --results ${SEEP_RESULTS_DIR})
  set_tests_properties(validation.kasama_reference.dh${dh} PROPERTIES
                       LABELS "validation;quick" TIMEOUT 300
                       ENVIRONMENT "${reference_single_thread}")
endforeach()
