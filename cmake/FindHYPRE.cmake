# FindHYPRE: LLNL hypre (BoomerAMG), which Debian ships without a CMake config; built with MPI,
# so the target carries MPI::MPI_C. Defines the imported target HYPRE::HYPRE and HYPRE_VERSION.
include(FindPackageHandleStandardArgs)
find_package(MPI QUIET COMPONENTS C)

find_path(HYPRE_INCLUDE_DIR HYPRE_parcsr_ls.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY HYPRE)
if(HYPRE_INCLUDE_DIR AND EXISTS ${HYPRE_INCLUDE_DIR}/HYPRE_config.h)
  file(STRINGS ${HYPRE_INCLUDE_DIR}/HYPRE_config.h _hypre_version REGEX "#define HYPRE_RELEASE_VERSION")
  string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" HYPRE_VERSION "${_hypre_version}")
endif()

find_package_handle_standard_args(HYPRE
  REQUIRED_VARS HYPRE_LIBRARY HYPRE_INCLUDE_DIR MPI_C_FOUND
  VERSION_VAR HYPRE_VERSION)

if(HYPRE_FOUND AND NOT TARGET HYPRE::HYPRE)
  add_library(HYPRE::HYPRE UNKNOWN IMPORTED)
  set_target_properties(HYPRE::HYPRE PROPERTIES
    IMPORTED_LOCATION ${HYPRE_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${HYPRE_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES MPI::MPI_C)
endif()
