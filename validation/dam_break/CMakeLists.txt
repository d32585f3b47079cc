# Dam breaks (validation/dam_break/dam_break_case.cpp): the dry bed against Koshizuka & Oka (1996)
# and Martin & Moyce (1952), and the wall impact against Buchner's (2002) sensor P1
# (data/README.md). Quick: L/20 to T = 8 (every figure judged) and the impact at H/20 (its targets
# and noise recorded: they are judged at the finest resolution); nightly: three
# resolutions each, the noise and the impact's targets judged at the finest. The quick runs write
# run files with 4 instants (results/runs/<case>/) for the report's flow pictures.
add_executable(dam_break_case dam_break_case.cpp)
target_link_libraries(dam_break_case PRIVATE seep seep_warnings CLI11::CLI11)

set(dam_break_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(dam_break_fronts --front-reference ${dam_break_data}/koshizuka_oka_1996.csv
    ${dam_break_data}/martin_moyce_1952_a1125.csv ${dam_break_data}/martin_moyce_1952_a225.csv)
set(dam_break_impact --pressure-reference ${dam_break_data}/buchner_2002_P1.csv
    --pressure-simulated ${dam_break_data}/marrone_2011_P1.csv ${dam_break_data}/decourcy_2024_P4.csv)
add_test(NAME validation.dam_break_2d.quick
         COMMAND dam_break_case ${PROJECT_SOURCE_DIR}/scenes/dam_break_2d.toml --dx 0.0073
                 ${dam_break_fronts} --case dam_break_2d
                 --results ${SEEP_RESULTS_DIR} --runs ${SEEP_RESULTS_DIR}/runs/dam_break_2d)
set_tests_properties(validation.dam_break_2d.quick PROPERTIES LABELS "validation;quick"
                     TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME validation.dam_break_2d
         COMMAND dam_break_case ${PROJECT_SOURCE_DIR}/scenes/dam_break_2d.toml
                 --dx 0.0073 0.00365 0.001825 ${dam_break_fronts} --case dam_break_2d
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.dam_break_2d PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 3600 PROCESSORS 2)
add_test(NAME validation.dam_break_impact_2d.quick
         COMMAND dam_break_case ${PROJECT_SOURCE_DIR}/scenes/dam_break_impact_2d.toml --dx 0.03
                 ${dam_break_impact} --judge-dx 0.0075
                 --case dam_break_impact_2d --results ${SEEP_RESULTS_DIR}
                 --runs ${SEEP_RESULTS_DIR}/runs/dam_break_impact_2d)
set_tests_properties(validation.dam_break_impact_2d.quick PROPERTIES LABELS "validation;quick"
                     TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME validation.dam_break_impact_2d
         COMMAND dam_break_case ${PROJECT_SOURCE_DIR}/scenes/dam_break_impact_2d.toml
                 --dx 0.03 0.015 0.0075 ${dam_break_impact} --case dam_break_impact_2d
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.dam_break_impact_2d PROPERTIES LABELS "validation;nightly"
                     TIMEOUT 3600 PROCESSORS 2)
