# The Kasama-type breakwater (shared/docs/kasama-type-scene.md): SPH gauge heads, held levels and
# piping against the independent seepage solver (validation/reference). One case, "kasama", for
# the scene's three models (variant key model=: isph_2d, slab_3d, reference_grid).
add_executable(kasama_case kasama_case.cpp)
target_link_libraries(kasama_case PRIVATE seep seep_reference seep_warnings CLI11::CLI11)

set(kasama_reference ${PROJECT_SOURCE_DIR}/scenes/reference/kasama_reference.toml)
set(kasama_scenes ${PROJECT_SOURCE_DIR}/scenes)
# Every dh at dx = 2 cm (window 5-8 s): both levels within their 2 mm at every dh since the
# zones hold their gauges' levels (sensor_trim = "offset": sea +0.35, +0.13, -0.46, -0.13 mm,
# harbour +0.04, +0.27, +1.11, +0.57 mm; before, the sea at dh = 40 mm read +2.32 mm;
# validation/README.md). Nightly: 4 runs, 3-6 min.
add_test(NAME validation.kasama
         COMMAND kasama_case ${kasama_scenes}/kasama_dh040_2d.toml ${kasama_scenes}/kasama_dh080_2d.toml
                 ${kasama_scenes}/kasama_dh120_2d.toml ${kasama_scenes}/kasama_dh145_2d.toml --dx 0.02
                 --window 3 --reference ${kasama_reference} --case kasama --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.kasama PROPERTIES LABELS "validation;nightly" TIMEOUT 3600
                     PROCESSORS 2)
# The quick tier's: dh = 145 mm at dx = 2 cm, its levels judged (-0.13 and +0.57 mm), the gauge
# heads and the piping map recorded (judged at dx <= 1 cm). 1 min. Its run file (a snapshot a
# second, the markers) goes to results/runs/kasama/ for the report's flow pictures. One thread,
# beside another case: two threads gained 1.24x on its 3000 particles (docs/performance.md).
add_test(NAME validation.kasama.quick
         COMMAND kasama_case ${kasama_scenes}/kasama_dh145_2d.toml --dx 0.02 --window 3
                 --reference ${kasama_reference} --case kasama --results ${SEEP_RESULTS_DIR}
                 --output ${SEEP_RESULTS_DIR}/runs/kasama)
set_tests_properties(validation.kasama.quick PROPERTIES LABELS "validation;quick" TIMEOUT 900
                     ENVIRONMENT OMP_NUM_THREADS=1)
# dh = 145 mm at dx = 1 cm, where the gauge heads are judged (RMS <= 2%, largest <= 5% of dh):
# 15 min on this 2-core machine.
add_test(NAME validation.kasama.fine
         COMMAND kasama_case ${kasama_scenes}/kasama_dh145_2d.toml --dx 0.01 --window 3
                 --reference ${kasama_reference} --case kasama --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.kasama.fine PROPERTIES LABELS "validation;nightly" TIMEOUT 3600
                     PROCESSORS 2)
# The observed order of the gauge heads' RMS error over dx = 2, 1, 0.5 cm, one test per dh (nightly,
# recorded, not judged: observed_order_head_rms_error). The 0.5 cm run dominates: 70 min on one
# thread here at dh = 145 mm (14936 steps, 37-41 thousand particles).
foreach(dh 040 080 120 145)
  add_test(NAME validation.kasama.convergence.dh${dh}
           COMMAND kasama_case ${kasama_scenes}/kasama_dh${dh}_2d.toml --dx 0.02 0.01 0.005 --window 3
                   --reference ${kasama_reference} --case kasama --results ${SEEP_RESULTS_DIR})
  set_tests_properties(validation.kasama.convergence.dh${dh} PROPERTIES LABELS "validation;nightly"
                       TIMEOUT 10800 PROCESSORS 2)
endforeach()
# The thin 3D slab (periodic across the flume) beside the 2D section at dx = 2 cm, dh = 145 mm:
# its gauge heads within 1% of dh of the section's, and both models' wall time. Over 6-11 s:
# 3-s means of one model differ from each other by up to 1.8% of dh (the basins' sloshing).
# The slab's sea zone holds the level its sea gauge reads (level_zones[].sensor): 0.69% of dh,
# 70 min on one thread beside another run (validation/README.md, "Three models").
add_test(NAME validation.kasama.slab
         COMMAND kasama_case ${kasama_scenes}/kasama_dh145_2d.toml ${kasama_scenes}/kasama_dh145_3d.toml
                 --dx 0.02 --window 5 --set time.t_end=11 --reference ${kasama_reference}
                 --case kasama --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.kasama.slab PROPERTIES LABELS "validation;nightly" TIMEOUT 7200
                     PROCESSORS 2)
