# gannet_fluid: PFEM particles, remeshing (CGAL), PSPG assembly, linear solvers (SuiteSparse).
# It never links gannet_structure (docs/design.md): the fluid only sees flat arrays of wall nodes.
file(GLOB GANNET_FLUID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gannet_fluid STATIC ${GANNET_FLUID_SOURCES})
target_link_libraries(gannet_fluid PUBLIC gannet_common Eigen3::Eigen
  PRIVATE CGAL::CGAL SuiteSparse::SuiteSparse gannet_warnings)
