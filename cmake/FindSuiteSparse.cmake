# FindSuiteSparse: UMFPACK and CHOLMOD with their ordering libraries (Debian's libsuitesparse-dev).
# SuiteSparse 5.12 on Debian 12 ships neither a CMake config nor a pkg-config file.
# Defines the imported target SuiteSparse::SuiteSparse.
find_path(SuiteSparse_INCLUDE_DIR NAMES umfpack.h cholmod.h PATH_SUFFIXES suitesparse)
set(_gannet_ss_libs umfpack cholmod amd colamd camd ccolamd suitesparseconfig)
set(SuiteSparse_LIBRARIES "")
foreach(_lib IN LISTS _gannet_ss_libs)
  find_library(SuiteSparse_${_lib}_LIBRARY NAMES ${_lib})
  if(SuiteSparse_${_lib}_LIBRARY)
    list(APPEND SuiteSparse_LIBRARIES ${SuiteSparse_${_lib}_LIBRARY})
  else()
    set(SuiteSparse_MISSING_LIB ${_lib})
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_umfpack_LIBRARY
  SuiteSparse_cholmod_LIBRARY SuiteSparse_amd_LIBRARY SuiteSparse_colamd_LIBRARY SuiteSparse_camd_LIBRARY
  SuiteSparse_ccolamd_LIBRARY SuiteSparse_suitesparseconfig_LIBRARY)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::SuiteSparse)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparse_LIBRARIES}")
endif()
