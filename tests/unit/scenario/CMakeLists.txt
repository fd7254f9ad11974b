# The scenario module: scene files for the synthetic bench.
fidpose_add_test(NAME test_scenario SOURCES test_yaml_tree.cpp LIBS fidpose::scenario)
