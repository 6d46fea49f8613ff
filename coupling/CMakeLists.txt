# gannet_coupling: the partitioned interface, the coupling schemes and the time loop.
# The only module that links both gannet_fluid and gannet_structure.
file(GLOB GANNET_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gannet_coupling STATIC ${GANNET_COUPLING_SOURCES})
target_link_libraries(gannet_coupling PUBLIC gannet_fluid gannet_structure
  PRIVATE Eigen3::Eigen gannet_warnings)
