# io unit tests, without the dlmfd executable: the scene reader, body files, checkpoint round
# trip, the field writer (read back with the HDF5 C API).
dlm_add_tests(NAME io_tests SOURCES test_scene_config.cpp test_body_file.cpp test_checkpoint.cpp
              test_field_writer.cpp LIBS dlm_io HDF5::HDF5 LABELS unit)
