add_test([=[ForceClosure.ExactAndProp1AgreeOnRandomTriples]=]  /work/main/build/tests/test_force_closure [==[--gtest_filter=ForceClosure.ExactAndProp1AgreeOnRandomTriples]==] --gtest_also_run_disabled_tests)
set_tests_properties([=[ForceClosure.ExactAndProp1AgreeOnRandomTriples]=]  PROPERTIES WORKING_DIRECTORY /work/main/build/tests SKIP_REGULAR_EXPRESSION [==[\[  SKIPPED \]]==])
set(  test_force_closure_TESTS ForceClosure.ExactAndProp1AgreeOnRandomTriples)
