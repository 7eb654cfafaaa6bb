# The small helpers of src/common, each on its own.
firetrack_add_test(common_tests
  SOURCES errno_text_test.cpp durable_file_test.cpp statistics_test.cpp
  LIBRARIES firetrack_common)
