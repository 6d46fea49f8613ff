# gannet_postproc: VTK writers, CSV history and probes, rendering. It reads plain arrays of the
# state and never changes it; it depends on neither gannet_fluid nor gannet_structure.
file(GLOB GANNET_POSTPROC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gannet_postproc STATIC ${GANNET_POSTPROC_SOURCES})
target_link_libraries(gannet_postproc PUBLIC gannet_common
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonMisc VTK::IOXML
  VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType
  VTK::RenderingAnnotation VTK::FiltersGeometry VTK::CommonColor gannet_warnings)
vtk_module_autoinit(TARGETS gannet_postproc MODULES ${VTK_LIBRARIES})
