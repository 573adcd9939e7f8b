# The `semap` program as a user runs it: exit codes and the messages they read.
function(semap_cli_test name)
  cmake_parse_arguments(T "" "EXPECT;ENV" "ARGS" ${ARGN})
  add_test(NAME ${name} COMMAND semap_cli ${T_ARGS})
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_EXPECT}")
  if(T_ENV)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${T_ENV}")
  endif()
endfunction()

semap_cli_test(cli_devices_lists_features ARGS devices --validation EXPECT "chosen: .*float atomics")
semap_cli_test(cli_devices_unknown_name ARGS devices ENV SEMAP_DEVICE=nonexistent
               EXPECT "SEMAP_DEVICE='nonexistent' matches no Vulkan device; devices:.*llvmpipe")
semap_cli_test(cli_devices_llvmpipe ARGS devices ENV SEMAP_DEVICE=llvmpipe EXPECT "chosen: llvmpipe")
semap_cli_test(cli_unknown_command ARGS frobnicate EXPECT "unknown command 'frobnicate'")
semap_cli_test(cli_unknown_option ARGS devices --colour EXPECT "unknown option --colour")
semap_cli_test(cli_devices_help ARGS devices --help EXPECT "usage: semap devices")

# The training tools' own tests, on Debian's interpreter (it sees python3-torch, -onnx, -opencv).
find_program(SEMAP_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SEMAP_DEBIAN_PYTHON)
  add_test(NAME train_python_tests
           COMMAND ${SEMAP_DEBIAN_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/tools/train -p test_*.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The CMake package: install into a temporary prefix, build tools/example with find_package(semap), run it.
add_test(NAME install_example
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_example -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_example.cmake)
