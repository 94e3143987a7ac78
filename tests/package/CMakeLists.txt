# A consumer of the installed package (fmt's find-package test): find_package(wip) and link. It asks
# for the core alone, so it finds Eigen, Boost, fmt and Threads and none of the heavier libraries
# (Ceres, NLopt, GiNaC, toml++, Highway) that the layers above the core link.
cmake_minimum_required(VERSION 3.18)
project(wip_consumer CXX)
find_package(wip REQUIRED COMPONENTS core)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE wip::core)
