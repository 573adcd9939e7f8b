find_package(GTest REQUIRED)

# Shared test support: the validated GPU context fixture and comparison helpers.
add_library(semap_test_support STATIC support/gpu_fixture.cpp support/compare.cpp support/ply_reader.cpp)
target_include_directories(semap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semap_test_support PUBLIC semap semap_tool_options GTest::gmock GTest::gtest)
semap_target_options(semap_test_support)

# semap_add_test(NAME sources...): one test program per engine stage, run by ctest as one test.
function(semap_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE semap_test_support GTest::gtest_main)
  semap_target_options(${name})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  # SEMAP_DATA: the real RGB-D data (../shared/data beside the project unless set).
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SEMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

foreach(stage gpu io slam segment cnn semantic pipeline export tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# The layering of engine/ (see engine/CMakeLists.txt), shown: a slam-layer source that includes
# a pipeline header must fail to compile for want of the header, not for any other reason.
add_test(NAME layering_rejects_upward_include
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target semap_layering_probe)
set_tests_properties(layering_rejects_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "pipeline/pipeline\\.hpp'?:? (No such file|file not found)")
