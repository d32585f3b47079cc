add_executable(taylor_green_case taylor_green_case.cpp)
target_link_libraries(taylor_green_case PRIVATE seep seep_warnings CLI11::CLI11)

# Nightly, and failing today (code-verification issue, open): L1 1.1% at nx = 100 (target
# 0.5%), and at nx = 25, 50 the strained lattice at the vortex's hyperbolic points spoils the
# flow (docs/method.md, section 11). It stays here so the report shows it; it joins the quick
# tier (nx = 25, 50, 100) once it passes.
add_test(NAME verification.taylor_green_2d
         COMMAND taylor_green_case ${PROJECT_SOURCE_DIR}/scenes/taylor_green_2d.toml
                 --resolutions 25 50 100 200 --case taylor_green_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.taylor_green_2d PROPERTIES LABELS "verification;nightly"
                     TIMEOUT 3600 PROCESSORS 2)
