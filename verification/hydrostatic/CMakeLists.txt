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

# Under the sanitizers (ctest --preset asan): the 2D tank at H/25 to t = 0.5 s (a quarter of
# the quick tier's run, 330 steps), with its tolerances.
add_test(NAME verification.hydrostatic_2d.sanitize
         COMMAND hydrostatic_case ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.toml
                 --resolutions 25 --set time.t_end=0.5 --case hydrostatic_2d_sanitize
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.hydrostatic_2d.sanitize PROPERTIES LABELS "sanitize"
                     TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)

# Long run (nightly): the 2D tank at H/25 for 1e5 steps (dt fixed at 1.5 ms to t = 150 s)
# within the quick tier's tolerances, its memory sampled for growth. Probes every 50 ms: the
# recorded series are the run's only intended growth. With the artificial viscosity C = 0.02
# (nu_a = 1.5e-3 m2/s here): without it the scheme amplifies a particle-pairing mode and a short
# surface wave from round-off (verification.stability_surface_spectrum) and the tank blows up
# at t = 54 s (23 s with the alpha term next to the surface as well; docs/method.md, section 14).
add_test(NAME verification.hydrostatic_2d.long_run
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/verification/common/long_run_memory.py
                 --max-growth-mb 2 -- $<TARGET_FILE:hydrostatic_case>
                 ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.toml --resolutions 25
                 --set time.dt=0.0015 --set time.t_end=150 --set output.probe_interval=0.05
                 --set solver.artificial_viscosity=0.02
                 --case hydrostatic_2d_long_run --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.hydrostatic_2d.long_run PROPERTIES
                     LABELS "verification;nightly" TIMEOUT 3600 ENVIRONMENT OMP_NUM_THREADS=1)
