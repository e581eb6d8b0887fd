# Tests of the exporters and plots (no device needed).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ptn_export_tests ${sources})
target_link_libraries(ptn_export_tests PRIVATE ptn_export ptn_data_render GTest::gtest_main ptn_warnings)
ptn_test_binary(ptn_export_tests)
gtest_discover_tests(ptn_export_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
