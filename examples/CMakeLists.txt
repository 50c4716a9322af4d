# Example programs. They may use well-kept Debian libraries the headers do not need:
# CLI11 for arguments, stb_image_write (libstb-dev) for PNG.
find_package(CLI11 CONFIG REQUIRED)
find_path(PHOTON_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(PHOTON_STB_LIBRARY stb REQUIRED)

add_library(photon_example_support INTERFACE)
target_include_directories(photon_example_support SYSTEM INTERFACE ${PHOTON_STB_INCLUDE_DIR})
target_link_libraries(photon_example_support INTERFACE ${PHOTON_STB_LIBRARY} CLI11::CLI11)

add_executable(photon-shoot photon_shoot.cpp)
target_link_libraries(photon-shoot PRIVATE photon::photon photon_example_support photon_warnings)
if(PHOTON_WITH_OPENMESH AND EXISTS ${PROJECT_SOURCE_DIR}/include/photon/mesh/mesh.hpp)
  target_link_libraries(photon-shoot PRIVATE photon::openmesh)
  target_compile_definitions(photon-shoot PRIVATE PHOTON_SHOOT_WITH_MESH=1)
endif()

add_executable(photon-minimal minimal.cpp)
target_link_libraries(photon-minimal PRIVATE photon::photon photon_warnings)

add_executable(photon-maps photon_maps.cpp)
target_link_libraries(photon-maps PRIVATE photon::photon photon_example_support photon_warnings)

add_executable(photon-render photon_render.cpp)
target_link_libraries(photon-render PRIVATE photon::photon photon_example_support photon_warnings)
if(PHOTON_WITH_OPENEXR)
  target_link_libraries(photon-render PRIVATE photon::openexr)
  target_compile_definitions(photon-render PRIVATE PHOTON_RENDER_WITH_OPENEXR=1)
endif()

# The MPI builds of photon-shoot and photon-render: the same code, run by `mpirun -n R` (the plain
# programs never link MPI). Only where photon::mpi is.
if(PHOTON_WITH_MPI)
  add_executable(photon-shoot-mpi photon_shoot.cpp)
  target_link_libraries(photon-shoot-mpi PRIVATE photon::mpi photon_example_support photon_warnings)
  target_compile_definitions(photon-shoot-mpi PRIVATE PHOTON_SHOOT_WITH_MPI=1)
  if(PHOTON_WITH_OPENMESH AND EXISTS ${PROJECT_SOURCE_DIR}/include/photon/mesh/mesh.hpp)
    target_link_libraries(photon-shoot-mpi PRIVATE photon::openmesh)
    target_compile_definitions(photon-shoot-mpi PRIVATE PHOTON_SHOOT_WITH_MESH=1)
  endif()
  add_executable(photon-render-mpi photon_render.cpp)
  target_link_libraries(photon-render-mpi PRIVATE photon::mpi photon_example_support photon_warnings)
  target_compile_definitions(photon-render-mpi PRIVATE PHOTON_RENDER_WITH_MPI=1)
  if(PHOTON_WITH_OPENEXR)
    target_link_libraries(photon-render-mpi PRIVATE photon::openexr)
    target_compile_definitions(photon-render-mpi PRIVATE PHOTON_RENDER_WITH_OPENEXR=1)
  endif()
endif()
