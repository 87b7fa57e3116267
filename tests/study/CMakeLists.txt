# study unit tests, without the dlmfd executable: metrics on synthetic series with known
# answers, the child-process and CSV helpers.
dlm_add_tests(NAME study_unit_tests SOURCES test_study_metrics.cpp test_process.cpp
              LIBS dlm_study LABELS unit)
