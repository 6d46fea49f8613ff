# gannet_structure: targets (rigid walls on Box2D, elastic beams on SUNDIALS IDA, B-splines).
# It never links gannet_fluid (docs/design.md).
file(GLOB GANNET_STRUCTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gannet_structure STATIC ${GANNET_STRUCTURE_SOURCES})
target_link_libraries(gannet_structure PUBLIC gannet_common
  PRIVATE box2d::box2d Eigen3::Eigen SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  SUNDIALS::sunlinsoldense gannet_warnings)
