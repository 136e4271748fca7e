lipbench_add_test(NAME util_tests SOURCES durations_test.cpp regex_test.cpp bounded_memo_test.cpp strings_test.cpp text_file_test.cpp LIBS lipbench::util)
