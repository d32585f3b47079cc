add_executable(operator_case operator_case.cpp)
target_link_libraries(operator_case PRIVATE seep seep_warnings CLI11::CLI11)
add_executable(ppe_case ppe_case.cpp)
target_link_libraries(ppe_case PRIVATE seep seep_warnings CLI11::CLI11)

# Quick tier: SPH operators on manufactured fields (2D nx 16-128, 3D nx 8-32; regular and
# perturbed lattices), and the PPE alone on a manufactured pressure (nx 20-160, every backend).
add_test(NAME verification.operators_mms
         COMMAND operator_case --dims 2 3 --resolutions 16 32 64 128 --resolutions-3d 8 16 24 32
                 --case operators_mms --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.ppe_mms
         COMMAND ppe_case --resolutions 20 40 80 160 --case ppe_mms --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.operators_mms verification.ppe_mms PROPERTIES
                     LABELS "verification;quick;sanitize" TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)

# Nightly: the same cases with finer resolutions.
add_test(NAME verification.operators_mms.fine
         COMMAND operator_case --dims 2 3 --resolutions 16 32 64 128 256 512
                 --resolutions-3d 8 16 24 32 48 64 --case operators_mms_fine
                 --results ${SEEP_RESULTS_DIR})
add_test(NAME verification.ppe_mms.fine
         COMMAND ppe_case --resolutions 20 40 80 160 320 --case ppe_mms_fine
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.operators_mms.fine verification.ppe_mms.fine PROPERTIES
                     LABELS "verification;nightly" TIMEOUT 3600 PROCESSORS 2)
