# Finds every dependency; a missing one stops configuration with the Debian package to install.
# scripts/demo and scripts/test install all of them (see README.md).

macro(gannet_require found package debian)
  if(NOT ${found})
    message(FATAL_ERROR "gannet needs ${package}, which was not found.\n"
      "Install it with:  apt-get install ${debian}\n"
      "(scripts/demo and scripts/test install every dependency for you.)")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
gannet_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)
find_package(CGAL QUIET)
gannet_require(CGAL_FOUND "CGAL" libcgal-dev)
find_package(SuiteSparse QUIET)
gannet_require(SuiteSparse_FOUND "SuiteSparse (UMFPACK, CHOLMOD)" libsuitesparse-dev)
find_package(SUNDIALS 6.4 QUIET COMPONENTS ida nvecserial sunmatrixdense sunlinsoldense)
gannet_require(SUNDIALS_FOUND "SUNDIALS 6.4 (IDA)" libsundials-dev)
find_package(box2d 2.4 QUIET)
gannet_require(box2d_FOUND "Box2D 2.4" libbox2d-dev)
# Debian's VTK is built with MPI: its VTK::mpi target names MPI::MPI_C, which must exist once the
# rendering modules are linked, and FindMPI needs the C language for it.
if(NOT TARGET MPI::MPI_C)
  enable_language(C)
  find_package(MPI QUIET COMPONENTS C)
endif()
find_package(VTK 9.1 QUIET COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingCore
  RenderingOpenGL2 InteractionStyle RenderingFreeType RenderingAnnotation FiltersGeometry CommonColor)
gannet_require(VTK_FOUND "VTK 9.1" libvtk9-dev)
find_package(tomlplusplus 3 QUIET)
gannet_require(tomlplusplus_FOUND "toml++ 3" libtomlplusplus-dev)
find_package(CLI11 2 QUIET)
gannet_require(CLI11_FOUND "CLI11 2" libcli11-dev)
find_package(fmt QUIET)
gannet_require(fmt_FOUND "fmt" libfmt-dev)
if(GANNET_BUILD_TESTS)
  find_package(GTest QUIET)
  gannet_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
if(GANNET_BUILD_BENCH)
  find_package(benchmark QUIET)
  gannet_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()
