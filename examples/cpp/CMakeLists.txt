# A program of your own on droptort's library: a search session from C++, with an optimizer of
# its own plugged into the registry. Against an install tree:
#   cmake --install build/release --prefix /tmp/droptort
#   cmake -S examples/cpp -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/droptort && cmake --build /tmp/consumer
#   /tmp/consumer/search_example
cmake_minimum_required(VERSION 3.25)
project(droptort_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# droptort's results do not depend on FMA contraction; a program that wants the CLI's bits
# compiles its own floating-point code the same way (only droptort's objects matter here).
add_compile_options(-ffp-contract=off)

find_package(droptort 0.1 REQUIRED)
add_executable(search_example search_example.cpp)
target_link_libraries(search_example PRIVATE droptort::search)
