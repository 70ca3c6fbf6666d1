# Tests of the base module: the binary file format (round trip, truncated, damaged and foreign
# files) and input keys (the first differing input is named).
roche_add_gtest(test_base
  SOURCES test_binary_archive.cc test_input_key.cc
  LIBS roche_base LABELS base)
