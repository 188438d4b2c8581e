# A project outside focusline that uses an installed libfocusline.
cmake_minimum_required(VERSION 3.18)
project(focusline_consumer LANGUAGES C)
find_package(focusline 0.1 REQUIRED CONFIG)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE focusline::focusline)
