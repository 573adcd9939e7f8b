# A program that uses an installed semap, as another project would:
#   cmake --install build --prefix PREFIX
#   cmake -S tools/example -B example-build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build example-build
#   example-build/semap_example [FRAMES]
cmake_minimum_required(VERSION 3.25)
project(semap_example LANGUAGES CXX)

find_package(semap 0.1 REQUIRED)

add_executable(semap_example semap_example.cpp)
target_link_libraries(semap_example PRIVATE semap::semap)
