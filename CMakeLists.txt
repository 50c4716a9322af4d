cmake_minimum_required(VERSION 3.20)
project(photon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 photon mapping with a spec-conformance harness")

set(PHOTON_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(PHOTON_BUILD_TESTS "Build the tests" ${PHOTON_IS_TOP_LEVEL})
option(PHOTON_BUILD_EXAMPLES "Build the example programs" ${PHOTON_IS_TOP_LEVEL})
option(PHOTON_BUILD_BENCH "Build the benchmarks" ${PHOTON_IS_TOP_LEVEL})
option(PHOTON_WITH_OPENMESH "Build the OpenMesh extension (photon::openmesh)" ON)
option(PHOTON_WITH_OPENEXR "Build the OpenEXR image writer (photon::openexr) when OpenEXR is found" ON)
option(PHOTON_WITH_MPI "Build the MPI extension (photon::mpi) and the MPI programs when MPI is found" ON)
option(PHOTON_WITH_CGAL "Build the CGAL exact-oracle tests and photon-check" ON)
option(PHOTON_SANITIZE "Build our own code with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(glm CONFIG REQUIRED)

# ---- the library: headers only, GLM and the standard library -------------------------------------
add_library(photon INTERFACE)
add_library(photon::photon ALIAS photon)
target_compile_features(photon INTERFACE cxx_std_20)
target_include_directories(photon INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(photon INTERFACE glm::glm)

set(photon_install_targets photon)
install(DIRECTORY include/photon DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "mesh" EXCLUDE PATTERN "mpi" EXCLUDE)

# ---- the OpenMesh extension ------------------------------------------------------------------------
if(PHOTON_WITH_OPENMESH)
  find_package(OpenMesh CONFIG)
  if(OpenMesh_FOUND)
    add_library(photon_openmesh INTERFACE)
    add_library(photon::openmesh ALIAS photon_openmesh)
    set_target_properties(photon_openmesh PROPERTIES EXPORT_NAME openmesh)
    target_link_libraries(photon_openmesh INTERFACE photon OpenMeshCore)
    install(DIRECTORY include/photon/mesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/photon)
    list(APPEND photon_install_targets photon_openmesh)
  else()
    message(STATUS "photon: OpenMesh not found, photon::openmesh is not built")
    set(PHOTON_WITH_OPENMESH OFF)
  endif()
endif()

# ---- the Embree backend (photon::embree, photon/mesh/embree_mesh.hpp): only where Embree 3 is ------
# Never required: without it (or with -DCMAKE_DISABLE_FIND_PACKAGE_embree=ON) everything else builds.
set(PHOTON_WITH_EMBREE OFF)
if(PHOTON_WITH_OPENMESH)
  find_package(embree 3 CONFIG)
  if(embree_FOUND)
    add_library(photon_embree INTERFACE)
    add_library(photon::embree ALIAS photon_embree)
    set_target_properties(photon_embree PROPERTIES EXPORT_NAME embree)
    target_link_libraries(photon_embree INTERFACE photon_openmesh embree)
    list(APPEND photon_install_targets photon_embree)
    set(PHOTON_WITH_EMBREE ON)
    message(STATUS "photon: Embree ${embree_VERSION} found, photon::embree is built")
  else()
    message(STATUS "photon: Embree 3 not found, photon::embree is not built")
  endif()
endif()

# ---- the OpenEXR writer (io/exr_image.hpp) ---------------------------------------------------------
if(PHOTON_WITH_OPENEXR)
  find_package(OpenEXR CONFIG)
  if(OpenEXR_FOUND)
    add_library(photon_openexr INTERFACE)
    add_library(photon::openexr ALIAS photon_openexr)
    set_target_properties(photon_openexr PROPERTIES EXPORT_NAME openexr)
    target_link_libraries(photon_openexr INTERFACE photon OpenEXR::OpenEXR)
    list(APPEND photon_install_targets photon_openexr)
  else()
    message(STATUS "photon: OpenEXR not found, photon::openexr is not built (photon-render writes PFM)")
    set(PHOTON_WITH_OPENEXR OFF)
  endif()
endif()

# ---- the MPI extension (photon::mpi, photon/mpi/): ranks share photon passes ---------------------
# Never required: without MPI (or with -DPHOTON_WITH_MPI=OFF) everything else builds, and no other
# header or program includes or links MPI.
if(PHOTON_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(photon_mpi INTERFACE)
    add_library(photon::mpi ALIAS photon_mpi)
    set_target_properties(photon_mpi PROPERTIES EXPORT_NAME mpi)
    target_link_libraries(photon_mpi INTERFACE photon MPI::MPI_CXX)
    install(DIRECTORY include/photon/mpi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/photon)
    list(APPEND photon_install_targets photon_mpi)
    message(STATUS "photon: MPI ${MPI_CXX_VERSION} found, photon::mpi is built (mpiexec: ${MPIEXEC_EXECUTABLE})")
  else()
    message(STATUS "photon: MPI not found, photon::mpi is not built")
    set(PHOTON_WITH_MPI OFF)
  endif()
endif()

install(TARGETS ${photon_install_targets} EXPORT photon-targets)
install(EXPORT photon-targets NAMESPACE photon::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/photon)
configure_package_config_file(cmake/photon-config.cmake.in
  ${PROJECT_BINARY_DIR}/photon-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/photon)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/photon-config-version.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/photon-config.cmake ${PROJECT_BINARY_DIR}/photon-config-version.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/photon)

# ---- our own programs: warnings are errors ---------------------------------------------------------
if(PHOTON_IS_TOP_LEVEL)
  add_library(photon_warnings INTERFACE)
  target_compile_options(photon_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
  if(PHOTON_SANITIZE)
    target_compile_options(photon_warnings INTERFACE
      -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(photon_warnings INTERFACE -fsanitize=address,undefined)
  endif()
endif()

if(PHOTON_BUILD_EXAMPLES)
  add_subdirectory(examples)
  if(EXISTS ${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt)
    add_subdirectory(tools)
  endif()
endif()
if(PHOTON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PHOTON_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
