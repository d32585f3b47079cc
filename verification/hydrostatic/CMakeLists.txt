add_executable(hydrostatic_case hydrostatic_case.cpp)
target_link_libraries(hydrostatic_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick tier: H/25, H/50, H/100 in 2D (observed order) and H/25 in 3D.
add_test(NAME verification.hydrostatic_2d
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.toml
                 --resolutions 25 50 100 --case hydrostatic_2d
                 --results ${SEEP_RESULTS_DIR} --runs ${SEEP_RESULTS_DIR}/runs)
# The half-spacing surface pressure removes the dx/(2H) offset (docs/method.md, section 5).
add_test(NAME verification.hydrostatic_2d.half_spacing
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.toml
                 --resolutions 25 50 100 --case hydrostatic_2d
                 --set solver.surface_pressure=half_spacing
                 --results ${SEEP_RESULTS_DIR} --runs ${SEEP_RESULTS_DIR}/runs)
add_test(NAME verification.hydrostatic_3d
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_3d.toml
                 --resolutions 25 --case hydrostatic_3d
                 --results ${SEEP_RESULTS_DIR} --runs ${SEEP_RESULTS_DIR}/runs)
set_tests_properties(verification.hydrostatic_2d verification.hydrostatic_2d.half_spacing
                     verification.hydrostatic_3d
                     PROPERTIES LABELS "verification;quick" TIMEOUT 1500
                     PROCESSORS 2) # OpenMP cases own both cores of the CI machine
