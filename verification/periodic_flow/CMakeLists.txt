add_executable(periodic_flow_case periodic_flow_case.cpp)
target_link_libraries(periodic_flow_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick: the Taylor-Green vortex at nx = 25, 50, 100 (~75 s): L1 <= 0.5% at nx = 100 judged;
# the order over these three is recorded (nx = 25 is small by a cancellation, docs/method.md
# section 11). Nightly adds nx = 200 (~15 min) and judges the order over 50, 100, 200.
add_test(NAME verification.taylor_green_2d
         COMMAND periodic_flow_case ${PROJECT_SOURCE_DIR}/scenes/taylor_green_2d.toml
                 --flow taylor_green --resolutions 25 50 100 --l1-tolerance 0.005
                 --l1-from-nx 100 --order-judged-from-nx 200 --case taylor_green_2d
                 --results ${SEEP_RESULTS_DIR})
# One thread, beside another case: two threads gained 1.54x (docs/performance.md).
set_tests_properties(verification.taylor_green_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.taylor_green_2d.fine
         COMMAND periodic_flow_case ${PROJECT_SOURCE_DIR}/scenes/taylor_green_2d.toml
                 --flow taylor_green --resolutions 25 50 100 200 --l1-tolerance 0.005
                 --l1-from-nx 100 --order-judged-from-nx 200 --case taylor_green_2d
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.taylor_green_2d.fine PROPERTIES LABELS "verification;nightly"
                     TIMEOUT 3600 PROCESSORS 2)

# Quick: the manufactured unsteady flow with a body force at nx = 25, 50, 100 (~90 s); the
# observed order of the L1 velocity error is judged (>= 1.5), the errors recorded.
add_test(NAME verification.forced_shear_cells_2d
         COMMAND periodic_flow_case ${PROJECT_SOURCE_DIR}/scenes/forced_shear_cells_2d.toml
                 --flow forced_shear_cells --resolutions 25 50 100
                 --case forced_shear_cells_2d --results ${SEEP_RESULTS_DIR})
# One thread, beside another case: two threads gained 1.54x (docs/performance.md).
set_tests_properties(verification.forced_shear_cells_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
