add_subdirectory(allocation)
lipbench_add_test(NAME planners_lip_llm_tests SOURCES lip_llm_test.cpp LIBS lipbench::planners)
