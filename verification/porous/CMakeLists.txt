add_executable(porous_column_case porous_column_case.cpp)
target_link_libraries(porous_column_case PRIVATE seep seep_warnings CLI11::CLI11)
add_executable(riccati_case riccati_case.cpp)
target_link_libraries(riccati_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick tier: Riccati start-up at three time steps (order in dt), the porous hydrostatic tank.
add_test(NAME verification.riccati_box_2d
         COMMAND riccati_case ${PROJECT_SOURCE_DIR}/scenes/riccati_box_2d.toml
                 --dt 0.0024 0.0012 0.0006 --case riccati_box_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.riccati_box_2d PROPERTIES LABELS "verification;quick" TIMEOUT 600
                     ENVIRONMENT OMP_NUM_THREADS=1) # one core: ctest runs another case beside it
add_test(NAME verification.porous_hydrostatic_2d
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/porous_hydrostatic_2d.toml
                 --resolutions 25 50 100 --case porous_hydrostatic_2d
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.porous_hydrostatic_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 1500 PROCESSORS 2)

# Darcy and Forchheimer columns (default: Darcy-velocity advection, smoothed resistance;
# docs/method.md, section 10). Quick: two resolutions, five forcings; nightly: three
# resolutions each (observed orders recorded), and the still-water tank with the paper's
# pore-velocity advection, which stays verified in still water.
add_test(NAME verification.darcy_column_2d
         COMMAND porous_column_case ${PROJECT_SOURCE_DIR}/scenes/darcy_column_2d.toml
                 --dx 0.01 0.005 --case darcy_column_2d --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.forchheimer_column_2d
         COMMAND porous_column_case ${PROJECT_SOURCE_DIR}/scenes/forchheimer_column_2d.toml
                 --dx 0.01 --forcing 0.274 0.971 4.98 14.9 29.9 --case forchheimer_column_2d
                 --results ${SEEP_RESULTS_DIR})
# One thread each, beside another case: two threads gained 1.27x and 1.37x here (small
# systems), so on two cores the quick tier is shorter with each on one (docs/performance.md).
set_tests_properties(verification.darcy_column_2d verification.forchheimer_column_2d
                     PROPERTIES LABELS "verification;quick" TIMEOUT 900
                     ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.darcy_column_2d.fine
         COMMAND porous_column_case ${PROJECT_SOURCE_DIR}/scenes/darcy_column_2d.toml
                 --dx 0.01 0.005 0.0025 --case darcy_column_2d --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.forchheimer_column_2d.fine
         COMMAND porous_column_case ${PROJECT_SOURCE_DIR}/scenes/forchheimer_column_2d.toml
                 --dx 0.01 0.005 0.0025 --forcing 4.98 14.9 --set time.dt=2.5e-4
                 --case forchheimer_column_2d
                 --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.porous_hydrostatic_2d_pore
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/porous_hydrostatic_2d.toml
                 --resolutions 25 50 100 --set solver.mound_advection=pore
                 --set solver.porosity_profile=sharp --case porous_hydrostatic_2d_pore
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.darcy_column_2d.fine verification.forchheimer_column_2d.fine
                     verification.porous_hydrostatic_2d_pore
                     PROPERTIES LABELS "verification;nightly" TIMEOUT 3600 PROCESSORS 2)

# Memory over a long run (nightly): the periodic porous box for 1e5 steps (t = 60 s) through the
# CLI, a checkpoint every 1e4 steps; no free surface, so it needs no artificial viscosity (the
# still tank does: docs/method.md, section 14). No snapshots: HDF5's caches grow with the objects of an open file
# until they plateau (about 20 MB over the first 200 snapshots), which is not the run's memory.
add_test(NAME verification.riccati_box_2d.long_run
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/verification/common/long_run_memory.py
                 --max-growth-mb 2 -- $<TARGET_FILE:seepsph> run
                 ${PROJECT_SOURCE_DIR}/scenes/riccati_box_2d.toml -q
                 -o ${CMAKE_BINARY_DIR}/test_output/riccati_long_run --set time.t_end=60
                 --set output.interval=0 --set output.probe_interval=0.1 --checkpoint-every 10000)
set_tests_properties(verification.riccati_box_2d.long_run PROPERTIES
                     LABELS "verification;nightly" TIMEOUT 1800 ENVIRONMENT OMP_NUM_THREADS=1)

# The quick condition (issue 36): upward seepage through a column of the Kasama mound's
# material, ramped through i_c; the markers' gradient, onset and share flagged at once under
# each piping criterion. Quick: dx = 2 cm; nightly: 2, 1, 0.5 cm (observed orders).
add_executable(quick_condition_case quick_condition_case.cpp)
target_link_libraries(quick_condition_case PRIVATE seep seep_warnings CLI11::CLI11)
add_test(NAME verification.quick_condition_column_2d
         COMMAND quick_condition_case ${PROJECT_SOURCE_DIR}/scenes/quick_condition_column_2d.toml
                 --dx 0.02 --case quick_condition_column_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.quick_condition_column_2d PROPERTIES
                     LABELS "verification;quick" TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.quick_condition_column_2d.fine
         COMMAND quick_condition_case ${PROJECT_SOURCE_DIR}/scenes/quick_condition_column_2d.toml
                 --dx 0.02 0.01 0.005 --case quick_condition_column_2d
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.quick_condition_column_2d.fine PROPERTIES
                     LABELS "verification;nightly" TIMEOUT 3600 ENVIRONMENT OMP_NUM_THREADS=1)

# The falling-head permeameter (issue 36): a soil column drains under its standpipe's falling
# level; the level against the column's ODE (Darcy: its closed form's quasi-steady limit).
# Quick: Darcy at dx = 2 cm; nightly: Darcy and Forchheimer at 2, 1, 0.5 cm (observed orders).
add_executable(falling_head_case falling_head_case.cpp)
target_link_libraries(falling_head_case PRIVATE seep seep_warnings CLI11::CLI11)
add_test(NAME verification.falling_head_2d
         COMMAND falling_head_case ${PROJECT_SOURCE_DIR}/scenes/falling_head_darcy_2d.toml
                 --dx 0.02 --case falling_head_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.falling_head_2d PROPERTIES
                     LABELS "verification;quick" TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.falling_head_2d.fine
         COMMAND falling_head_case ${PROJECT_SOURCE_DIR}/scenes/falling_head_darcy_2d.toml
                 --dx 0.02 0.01 0.005 --case falling_head_2d --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.falling_head_2d.forchheimer
         COMMAND falling_head_case ${PROJECT_SOURCE_DIR}/scenes/falling_head_forchheimer_2d.toml
                 --dx 0.02 0.01 0.005 --case falling_head_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.falling_head_2d.fine verification.falling_head_2d.forchheimer
                     PROPERTIES LABELS "verification;nightly" TIMEOUT 3600
                     ENVIRONMENT OMP_NUM_THREADS=1)
