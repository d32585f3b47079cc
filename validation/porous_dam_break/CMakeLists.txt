add_executable(porous_dam_break_case porous_dam_break_case.cpp)
target_link_libraries(porous_dam_break_case PRIVATE seep seep_warnings CLI11::CLI11)

# Liu et al. (1999) porous dam break against the measured free-surface profiles (digitised as
# published with the olaFlow tutorial CR35_dambreak; data/README.md). dx = 1 cm and 5 mm (the
# issue's resolution, judged), the paper's Irmay drag; .fine: three resolutions (observed
# orders, self-convergence) and the Ergun drag as the alternative. Both nightly while they fail
# (the RMS misses 1.5 cm from t = 0.75 s on with either law; validation/README.md): a failing
# quick tier would stop every change from landing. The first moves to the quick tier once it
# passes.
set(LIU1999_PROFILES ${CMAKE_CURRENT_SOURCE_DIR}/data/liu1999_free_surface_profiles.csv)
add_test(NAME validation.porous_dam_break_2d
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 0.005 --drag-law irmay
                 --case porous_dam_break_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.porous_dam_break_2d PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 900 PROCESSORS 2)
add_test(NAME validation.porous_dam_break_2d.fine
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 0.005 0.0025 --drag-law irmay ergun
                 --case porous_dam_break_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.porous_dam_break_2d.fine PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 7200 PROCESSORS 2)
