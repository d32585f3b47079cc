# Free-surface dynamics with an exact answer: the standing wave of linear theory.
add_executable(standing_wave_case standing_wave_case.cpp)
target_link_libraries(standing_wave_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick: the third mode (k = 3 pi / L, kH = 4.7: deep water; a = 5 mm) at H/10, H/20, H/40
# (~4 min on one thread): omega -2.7 %, -0.48 %, +0.21 %, the order judged (>= 1; 1.8) and the
# frequency within 1% at H/40. The first mode (kH = pi/2) is within 0.3 % at every resolution
# from H/10 on, too close to what the crossings resolve for an order: nightly, with H/80, the
# order recorded. Nightly also runs the third mode to H/80.
set(standing_wave ${PROJECT_SOURCE_DIR}/scenes/standing_wave_2d.toml --case standing_wave_2d
    --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.standing_wave_2d
         COMMAND standing_wave_case ${standing_wave} --mode 3 --amplitude 0.005
                 --resolutions 10 20 40)
# One thread, beside another case: two threads gained 1.38x (docs/performance.md).
set_tests_properties(verification.standing_wave_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.standing_wave_2d.fine
         COMMAND standing_wave_case ${standing_wave} --mode 3 --amplitude 0.005
                 --resolutions 10 20 40 80)
add_test(NAME verification.standing_wave_2d.first_mode
         COMMAND standing_wave_case ${standing_wave} --resolutions 10 20 40 80 --order-recorded)
set_tests_properties(verification.standing_wave_2d.fine verification.standing_wave_2d.first_mode
                     PROPERTIES LABELS "verification;nightly" TIMEOUT 3600 PROCESSORS 2)

# A solitary wave on a flat bed (a / H = 0.1, Grimshaw's third-order start, crest 10 H from the
# left wall of a 40 H tank), measured over 10 depths after 10 of settling (the start's lag lasts
# about 8: solitary_wave_case.cpp): amplitude within 2 % and speed within 1 % of sqrt(g (H + a)),
# the surface read as the water's depth over each column, judged at the finest resolution of the
# nightly run. Measured (amg_cg, two threads; H/40 332 s, the quick run 76 s): speed -1.84 %
# (H/10), -1.08 % (H/14), -0.48 % (H/20), -0.60 % (H/40); A / a over depths 10-20 0.992-1.009
# at H/40, 1.030-1.043 at H/20 (its start's staircase: docs/method.md, section 4), so the quick
# run records both.
add_executable(solitary_wave_case solitary_wave_case.cpp)
target_link_libraries(solitary_wave_case PRIVATE seep seep_warnings CLI11::CLI11)
set(solitary_wave ${PROJECT_SOURCE_DIR}/scenes/solitary_wave_2d.toml --case solitary_wave_2d
    --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.solitary_wave_2d COMMAND solitary_wave_case ${solitary_wave}
                                                    --resolutions 10 14 20 --targets-recorded)
set_tests_properties(verification.solitary_wave_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 PROCESSORS 2)
add_test(NAME verification.solitary_wave_2d.fine COMMAND solitary_wave_case ${solitary_wave}
                                                         --resolutions 10 20 40)
set_tests_properties(verification.solitary_wave_2d.fine PROPERTIES LABELS "verification;nightly"
                     TIMEOUT 3600 PROCESSORS 2)
