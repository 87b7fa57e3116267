dlm_add_tests(NAME core_tests SOURCES RegistryTest.cpp LIBS dlm_core LABELS unit)
