# niftilib (Debian libnifti2-dev): NIfTI-1 and NIfTI-2 I/O. Debian 12's exported NIFTITargets.cmake
# points at /usr/lib instead of the multiarch folder, so find the library by hand.
find_path(NIFTILIB_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(NIFTILIB_NIFTI2 nifti2)
find_library(NIFTILIB_ZNZ znz)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(NiftiLib REQUIRED_VARS NIFTILIB_NIFTI2 NIFTILIB_ZNZ NIFTILIB_INCLUDE_DIR)
if(NiftiLib_FOUND AND NOT TARGET NiftiLib::nifti2)
  add_library(NiftiLib::nifti2 UNKNOWN IMPORTED)
  set_target_properties(NiftiLib::nifti2 PROPERTIES IMPORTED_LOCATION "${NIFTILIB_NIFTI2}"
    INTERFACE_INCLUDE_DIRECTORIES "${NIFTILIB_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${NIFTILIB_ZNZ};ZLIB::ZLIB;m")
endif()
