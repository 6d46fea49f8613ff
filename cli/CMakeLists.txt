# gannet_cli: the command line (run, render, validate, sweep) as a library function, and the
# gannet program that is only that function. A program built outside gannet's tree against the
# installed package links gannet::cli to get the same commands with target types of its own.
add_library(gannet_cli STATIC cli.cpp)
target_link_libraries(gannet_cli PUBLIC gannet_validation PRIVATE CLI11::CLI11 gannet_warnings)

add_executable(gannet main.cpp)
target_link_libraries(gannet PRIVATE gannet_cli gannet_warnings)
set_target_properties(gannet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${GANNET_BIN_DIR})
add_dependencies(gannet gannet_plot_scripts)
