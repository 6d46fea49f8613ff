# A target type added outside gannet's tree (README, "How to add a target"): a separate project
# that finds the installed gannet, defines the type "spring_plate", registers it with the case
# format, and builds a program that is gannet's command line with that type added.
#
#   cmake --install build --prefix /tmp/gannet                 # in gannet's tree
#   cmake -S examples/custom_target -B /tmp/spring -DCMAKE_PREFIX_PATH=/tmp/gannet
#   cmake --build /tmp/spring
#   /tmp/spring/gannet_spring run examples/custom_target/bird_on_spring.toml --out /tmp/run
cmake_minimum_required(VERSION 3.20)
project(gannet_spring LANGUAGES CXX)

find_package(gannet 0.1 REQUIRED)

add_executable(gannet_spring main.cpp spring_plate.cpp)
target_link_libraries(gannet_spring PRIVATE gannet::cli)
