# The Kasama-type breakwater (shared/docs/kasama-type-scene.md): SPH gauge heads, held levels and
# piping against the independent seepage solver (validation/reference).
add_executable(kasama_case kasama_case.cpp)
target_link_libraries(kasama_case PRIVATE seep seep_reference seep_warnings CLI11::CLI11)

set(kasama_reference ${PROJECT_SOURCE_DIR}/scenes/reference/kasama_reference.toml)
# dh = 145 mm at dx = 2 cm. Nightly, not quick, while it fails: the free surface of the sea
# basin does not settle (the levels are not held, docs/method.md section 13), and a failing
# quick tier would stop every change from landing. It moves to the quick tier once it passes.
add_test(NAME validation.kasama_2d
         COMMAND kasama_case ${PROJECT_SOURCE_DIR}/scenes/kasama_dh145_2d.toml --dx 0.02
                 --reference ${kasama_reference} --case kasama_2d --results ${SEEP_RESULTS_DIR})
set_tests_properties(validation.kasama_2d PROPERTIES LABELS "validation;nightly" TIMEOUT 3600
                     PROCESSORS 2)
