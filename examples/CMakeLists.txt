add_executable(focusline_demo focusline_demo.c)
target_compile_options(focusline_demo PRIVATE ${FOCUSLINE_WARNINGS})
target_link_libraries(focusline_demo PRIVATE focusline ${MATH_LIBRARY})
