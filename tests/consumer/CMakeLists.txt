# A project of someone else's that uses the installed photon package:
#   cmake -S tests/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(photon_consumer LANGUAGES CXX)

find_package(photon CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE photon::photon)

enable_testing()
add_test(NAME consumer_shoots_photons COMMAND consumer)
