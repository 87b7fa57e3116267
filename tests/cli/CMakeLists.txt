# End-to-end tests of the `dlmfd` executable: bad input, check, run.json.
dlm_add_tests(NAME cli_tests SOURCES test_cli.cpp LIBS dlm_io LABELS scene)
add_dependencies(cli_tests dlmfd)
# `dlmfd study`: bad study input, tiny ladders, reuse, the plot (tests/cli/test_study.cpp).
dlm_add_tests(NAME study_tests SOURCES test_study.cpp LIBS dlm_study LABELS scene)
add_dependencies(study_tests dlmfd)
