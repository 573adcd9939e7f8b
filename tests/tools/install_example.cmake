# The installed package as a user meets it (ctest install_example): install libsemap's
# development files into a fresh prefix, configure and build tools/example against it with
# find_package(semap) alone, and run the example on a few frames with Vulkan validation.
#   cmake -DBUILD=<build dir> -DSOURCE=<project root> -DPREFIX=<temp prefix> -DGENERATOR=<gen> -P install_example.cmake
foreach(v BUILD SOURCE PREFIX GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_example.cmake: -D${v}=... is required")
  endif()
endforeach()

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
endfunction()

file(REMOVE_RECURSE ${PREFIX})
step("install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX}/usr --component semap_development)
step("configure the example" ${CMAKE_COMMAND} -S ${SOURCE}/tools/example -B ${PREFIX}/example-build -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${PREFIX}/usr -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
step("build the example" ${CMAKE_COMMAND} --build ${PREFIX}/example-build)
step("run the example" ${PREFIX}/example-build/semap_example 3 --validation)
