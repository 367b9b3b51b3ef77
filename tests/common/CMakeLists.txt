add_executable(test_h5 test_h5.cpp)
target_link_libraries(test_h5 PRIVATE densus_h5 GTest::gtest_main densus_warnings)
gtest_discover_tests(test_h5)
