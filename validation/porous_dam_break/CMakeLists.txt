add_executable(porous_dam_break_case porous_dam_break_case.cpp)
target_link_libraries(porous_dam_break_case PRIVATE seep seep_warnings CLI11::CLI11)

# Liu et al. (1999) porous dam break against the measured free-surface profiles (digitised as
# published with the olaFlow tutorial CR35_dambreak; data/README.md). The scene's drag, Ergun's
# constants in their own head-loss form (drag_form = "head_loss"), is the stated choice and is
# judged (RMS <= 1.5 cm at dx = 5 mm); the paper's Irmay law in the paper's form runs beside it,
# recorded. dx = 1 cm and 5 mm; .fine: three resolutions (observed orders, self-convergence).
# Both nightly while the choice misses the target at t = 0.35 s (1.57 cm at 5 mm;
# validation/README.md): a failing quick tier would stop every change from landing. The first
# moves to the quick tier once it passes. With the scene's neighbor-count surface test every
# resolution of .fine reaches t = 1.95 s (Ergun); it fails on the same 0.35 s record.
set(LIU1999_PROFILES ${CMAKE_CURRENT_SOURCE_DIR}/data/liu1999_free_surface_profiles.csv)
set(LIU1999_LAWS --drag-law ergun:head_loss irmay:paper)
add_test(NAME validation.porous_dam_break_2d
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 0.005 ${LIU1999_LAWS}
                 --case porous_dam_break_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.porous_dam_break_2d PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 900 PROCESSORS 2)
add_test(NAME validation.porous_dam_break_2d.fine
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 0.005 0.0025 ${LIU1999_LAWS}
                 --case porous_dam_break_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.porous_dam_break_2d.fine PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 7200 PROCESSORS 2)
# Quick: both laws at dx = 1 cm to t = 1.95 s (recorded; the target is judged at 5 mm), so the
# main job's report has the case's profiles and a divergence of either run fails the tier. The run
# files (the particles at t = 0 and the measured times) go to results/runs/porous_dam_break_2d/
# for the report's flow pictures.
add_test(NAME validation.porous_dam_break_2d.quick
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 ${LIU1999_LAWS}
                 --case porous_dam_break_2d --results ${SEEP_RESULTS_DIR}
                 --runs ${SEEP_RESULTS_DIR}/runs/porous_dam_break_2d)
set_tests_properties(validation.porous_dam_break_2d.quick PROPERTIES LABELS "validation;quick"
                     TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
# The scene's time.t_end bounds the run; one before the first measured time is refused.
add_test(NAME validation.porous_dam_break_2d.t_end_before_profiles
         COMMAND porous_dam_break_case ${PROJECT_SOURCE_DIR}/scenes/porous_dam_break_2d.toml
                 --reference ${LIU1999_PROFILES} --dx 0.01 --set time.t_end=0.2
                 --results ${CMAKE_CURRENT_BINARY_DIR}/t_end_before_profiles)
set_tests_properties(validation.porous_dam_break_2d.t_end_before_profiles PROPERTIES
  LABELS "validation;quick" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "time.t_end = 0.2 s ends before the first measured profile \\(t = 0.35 s\\)")
