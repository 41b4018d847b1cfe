# Every third-party dependency is found here, once. Packages: deps/debian-packages.txt.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Debian's VTK 9.1 config references MPI::MPI_C even for modules that never use MPI.
# We link no MPI module, so an empty imported target satisfies it without openmpi.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  IOImage IOGeometry IOLegacy IOPLY IOXML
  FiltersCore FiltersGeneral FiltersGeometry FiltersModeling FiltersSources
  ImagingCore ImagingGeneral)

# GDCM: Debian's CMake config is incomplete; use its plain libraries and link
# libvtkgdcm by path (it exports no vtkgdcm target).
find_path(GDCM_INCLUDE_DIR gdcmReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
find_library(GDCM_MSFF gdcmMSFF REQUIRED)
find_library(GDCM_DSED gdcmDSED REQUIRED)
find_library(GDCM_COMMON gdcmCommon REQUIRED)
find_library(VTKGDCM_LIB NAMES vtkgdcm-9.1 vtkgdcm REQUIRED)
add_library(incise_gdcm INTERFACE)
target_include_directories(incise_gdcm SYSTEM INTERFACE ${GDCM_INCLUDE_DIR})
target_link_libraries(incise_gdcm INTERFACE ${VTKGDCM_LIB} ${GDCM_MSFF} ${GDCM_DSED} ${GDCM_COMMON})

find_package(CGAL REQUIRED)

# GL: OSMesa always (the default offscreen backend). We never link libGL or
# libOSMesa's gl* symbols directly: all entry points come from GetProcAddress.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
if(INCISE_WITH_GLFW)
  pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
  if(NOT GLFW3_FOUND)
    set(INCISE_WITH_GLFW OFF)
  endif()
endif()
if(INCISE_WITH_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(NOT EGL_FOUND)
    set(INCISE_WITH_EGL OFF)
  endif()
endif()
find_program(GLSLANG_VALIDATOR glslangValidator)
# PLplot with its cairo drivers (pngcairo, svgcairo): the plots of incise study.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
