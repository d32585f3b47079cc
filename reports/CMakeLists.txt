# The Python report tools' unit tests (order fitting, GCI, record reader, variants, sections,
# history, a full report from synthetic records, the flow pictures and reports/snapshot.py on a
# run file seepsph writes; a headless-Chromium check that is skipped when chromium is absent).
# Part of the quick tier through the unit label.
add_test(NAME unit.reports
         COMMAND ${Python3_EXECUTABLE} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
set_tests_properties(unit.reports PROPERTIES LABELS "unit" TIMEOUT 600
                     ENVIRONMENT "MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_BINARY_DIR}/mplconfig;SEEPSPH=$<TARGET_FILE:seepsph>")
