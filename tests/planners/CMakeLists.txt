add_subdirectory(allocation)
lipbench_add_test(NAME planners_lip_llm_tests SOURCES lip_llm_test.cpp LIBS lipbench::planners)
lipbench_add_test(NAME planners_roco_tests SOURCES roco_test.cpp LIBS lipbench::planners)
lipbench_add_test(NAME planners_smart_llm_tests SOURCES smart_llm_test.cpp plan_language_test.cpp LIBS lipbench::planners)
