# ctest driver for one fuzz target (cmake -P): copies the seed corpus to WORK, fuzzes for SECONDS
# and fails on any crash, leak, timeout or sanitizer report; the artifact that crashed is named
# in the output (copy it into tests/fuzz/<target>/ as a regression input once fixed).
if(NOT MAX_LEN)
  set(MAX_LEN 65536)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
file(GLOB seeds ${SEEDS}/*)
list(FILTER seeds EXCLUDE REGEX "README\\.md$")
file(COPY ${seeds} DESTINATION ${WORK}/corpus)
# OpenCV reads OPENCV_IO_MAX_IMAGE_PIXELS once, when it is loaded: a target cannot set it for
# itself (fuzz_image tried), so the driver does: 2048² decoded pixels at most while fuzzing.
execute_process(COMMAND ${CMAKE_COMMAND} -E env OPENCV_IO_MAX_IMAGE_PIXELS=4194304 ${TARGET} -max_total_time=${SECONDS} -print_final_stats=1 -timeout=10 -rss_limit_mb=2048
                        -max_len=${MAX_LEN} -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus
                RESULT_VARIABLE rc ERROR_VARIABLE log OUTPUT_VARIABLE out)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${log}")
string(REGEX MATCH "stat::peak_rss_mb: *[0-9]+" rss "${log}")
file(GLOB crashes ${WORK}/artifacts/*)
message("${TARGET}: ${runs}, ${rss}, exit ${rc}, ${SECONDS} s")
if(NOT rc EQUAL 0 OR crashes)
  string(LENGTH "${log}" n)
  if(n GREATER 6000)
    math(EXPR from "${n} - 6000")
    string(SUBSTRING "${log}" ${from} 6000 log)
  endif()
  message("${log}")
  message(FATAL_ERROR "fuzzing found a problem; inputs kept in ${WORK}/artifacts: ${crashes}")
endif()
