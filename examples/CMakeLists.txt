# Example programs. They may use well-kept Debian libraries the headers do not need:
# CLI11 for arguments, stb_image_write (libstb-dev) for PNG.
find_package(CLI11 CONFIG REQUIRED)
find_path(PHOTON_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(PHOTON_STB_LIBRARY stb REQUIRED)

add_library(photon_example_support INTERFACE)
target_include_directories(photon_example_support SYSTEM INTERFACE ${PHOTON_STB_INCLUDE_DIR})
target_link_libraries(photon_example_support INTERFACE ${PHOTON_STB_LIBRARY} CLI11::CLI11)

# photon-shoot and photon-render are compiled once, as a library with the program's program_main
# (cluster.hpp), and linked with main_local.cpp; with photon::mpi, also with main_mpi.cpp as
# photon-shoot-mpi and photon-render-mpi (the plain programs never link MPI).
add_library(photon_shoot_program STATIC photon_shoot.cpp)
target_link_libraries(photon_shoot_program PRIVATE photon::photon photon_example_support photon_warnings)
if(PHOTON_WITH_OPENMESH AND EXISTS ${PROJECT_SOURCE_DIR}/include/photon/mesh/mesh.hpp)
  target_link_libraries(photon_shoot_program PRIVATE photon::openmesh)
  target_compile_definitions(photon_shoot_program PRIVATE PHOTON_SHOOT_WITH_MESH=1)
endif()
add_executable(photon-shoot main_local.cpp)
target_link_libraries(photon-shoot PRIVATE photon_shoot_program photon::photon photon_warnings)

add_executable(photon-minimal minimal.cpp)
target_link_libraries(photon-minimal PRIVATE photon::photon photon_warnings)

add_executable(photon-maps photon_maps.cpp)
target_link_libraries(photon-maps PRIVATE photon::photon photon_example_support photon_warnings)

add_library(photon_render_program STATIC photon_render.cpp)
target_link_libraries(photon_render_program PRIVATE photon::photon photon_example_support photon_warnings)
if(PHOTON_WITH_OPENEXR)
  target_link_libraries(photon_render_program PRIVATE photon::openexr)
  target_compile_definitions(photon_render_program PRIVATE PHOTON_RENDER_WITH_OPENEXR=1)
endif()
add_executable(photon-render main_local.cpp)
target_link_libraries(photon-render PRIVATE photon_render_program photon::photon photon_warnings)

if(PHOTON_WITH_MPI)
  foreach(program shoot render)
    add_executable(photon-${program}-mpi main_mpi.cpp)
    target_link_libraries(photon-${program}-mpi PRIVATE photon_${program}_program photon::mpi photon_warnings)
  endforeach()
endif()
