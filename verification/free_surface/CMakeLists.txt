# Free-surface dynamics with an exact answer: the standing wave of linear theory.
add_executable(standing_wave_case standing_wave_case.cpp)
target_link_libraries(standing_wave_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick: H/10, H/20, H/40 (~2.5 min on one thread): the frequency within 1% at H/40; the order
# recorded (the errors are 0.1-0.2% at every resolution, near what the crossings resolve).
# Nightly adds H/80 and judges the order (>= 1).
set(standing_wave ${PROJECT_SOURCE_DIR}/scenes/standing_wave_2d.toml --case standing_wave_2d
    --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.standing_wave_2d
         COMMAND standing_wave_case ${standing_wave} --resolutions 10 20 40 --order-recorded)
set_tests_properties(verification.standing_wave_2d PROPERTIES LABELS "verification;quick"
                     TIMEOUT 900 PROCESSORS 2)
add_test(NAME verification.standing_wave_2d.fine
         COMMAND standing_wave_case ${standing_wave} --resolutions 10 20 40 80)
set_tests_properties(verification.standing_wave_2d.fine PROPERTIES LABELS "verification;nightly"
                     TIMEOUT 3600 PROCESSORS 2)
