# gannet_validation: `gannet validate`, its run plan, child processes, studies, report and plots.
# It reads and resolves case files (gannet_cases) to plan its runs. Only the gannet program
# (the command line, cli/) and tests/test_validate.cpp link it.
file(GLOB GANNET_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gannet_validation STATIC ${GANNET_VALIDATION_SOURCES})
target_include_directories(gannet_validation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(gannet_validation PUBLIC gannet_cases PRIVATE gannet_warnings)

# The cases it runs and the planar-jet, gate-tip and dam-break references it compares
# with are compiled in, like the default case, so that it runs from any folder. Its plot scripts
# are data files: copied to share/gannet/plots beside the program's bin/ in the build tree and in
# an install, where the program finds them from its own path (GANNET_PLOTS_DIR overrides). The git
# commit for its report is common/version.hpp's.
set(GANNET_VALIDATE_INPUTS ${PROJECT_SOURCE_DIR}/cases/jet_plate.toml
  ${PROJECT_SOURCE_DIR}/cases/bird_plate_hemi.toml
  ${PROJECT_SOURCE_DIR}/cases/bird_plate_flat.toml
  ${PROJECT_SOURCE_DIR}/cases/gate_dam_break.toml
  ${PROJECT_SOURCE_DIR}/cases/bird_leading_edge.toml
  ${PROJECT_SOURCE_DIR}/cases/bird_leading_edge_offset.toml
  ${PROJECT_SOURCE_DIR}/cases/dam_break.toml
  ${PROJECT_SOURCE_DIR}/cases/piston.toml
  ${PROJECT_SOURCE_DIR}/tests/data/martin_moyce1952_dam_break.csv
  ${PROJECT_SOURCE_DIR}/tests/data/planar_jet_pressure_profile.csv
  ${PROJECT_SOURCE_DIR}/tests/data/antoci2007_gate_tip.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GANNET_VALIDATE_INPUTS})
file(READ ${PROJECT_SOURCE_DIR}/cases/jet_plate.toml GANNET_VALIDATE_JET_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/bird_plate_hemi.toml GANNET_VALIDATE_HEMI_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/bird_plate_flat.toml GANNET_VALIDATE_FLAT_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/gate_dam_break.toml GANNET_VALIDATE_GATE_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/bird_leading_edge.toml GANNET_VALIDATE_EDGE_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/bird_leading_edge_offset.toml GANNET_VALIDATE_EDGE_OFFSET_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/dam_break.toml GANNET_VALIDATE_DAM_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/cases/piston.toml GANNET_VALIDATE_PISTON_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/tests/data/martin_moyce1952_dam_break.csv GANNET_VALIDATE_DAM_REFERENCE_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/tests/data/planar_jet_pressure_profile.csv GANNET_VALIDATE_PROFILE_TEXT)
file(READ ${PROJECT_SOURCE_DIR}/tests/data/antoci2007_gate_tip.csv GANNET_VALIDATE_GATE_TIP_TEXT)
configure_file(build.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/validation/build.hpp @ONLY)

# The plot scripts beside the program in the build tree, as an install lays them out.
file(GLOB GANNET_PLOT_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plots/*.py)
set(GANNET_PLOT_COPIES "")
foreach(script IN LISTS GANNET_PLOT_SCRIPTS)
  get_filename_component(name ${script} NAME)
  set(copy ${PROJECT_BINARY_DIR}/share/gannet/plots/${name})
  add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E copy ${script} ${copy}
    DEPENDS ${script} VERBATIM)
  list(APPEND GANNET_PLOT_COPIES ${copy})
endforeach()
add_custom_target(gannet_plot_scripts ALL DEPENDS ${GANNET_PLOT_COPIES})
install(FILES ${GANNET_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/gannet/plots)
