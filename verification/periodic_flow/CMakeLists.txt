add_executable(periodic_flow_case periodic_flow_case.cpp)
target_link_libraries(periodic_flow_case PRIVATE seep seep_warnings CLI11::CLI11)

# Nightly, and failing today (code-verification issue, open): L1 1.1% at nx = 100 (target
# 0.5%), and at nx = 25, 50 the strained lattice at the vortex's hyperbolic points spoils the
# flow (docs/method.md, section 11). It stays here so the report shows it; it joins the quick
# tier (nx = 25, 50, 100) once it passes.
add_test(NAME verification.taylor_green_2d
         COMMAND periodic_flow_case ${PROJECT_SOURCE_DIR}/scenes/taylor_green_2d.toml
                 --flow taylor_green --resolutions 25 50 100 200 --l1-tolerance 0.005
                 --l1-from-nx 100 --case taylor_green_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.taylor_green_2d PROPERTIES LABELS "verification;nightly"
                     TIMEOUT 3600 PROCESSORS 2)

# Quick: the manufactured unsteady flow with a body force at nx = 25, 50, 100 (~1 min); the
# observed order of the L1 velocity error is judged (>= 1.5), the errors recorded.
add_test(NAME verification.forced_shear_cells_2d
         COMMAND periodic_flow_case ${PROJECT_SOURCE_DIR}/scenes/forced_shear_cells_2d.toml
                 --flow forced_shear_cells --resolutions 25 50 100
                 --case forced_shear_cells_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.forced_shear_cells_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 PROCESSORS 2)
