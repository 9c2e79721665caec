cmake_minimum_required(VERSION 3.25)
project(granrheo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# All dependencies come from Debian 12 packages (see setup.sh).
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(Boost 1.74 REQUIRED)          # Boost.Graph is header-only
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Catch2 2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
# The libraries also go into the Python module (python/), a shared object: position-independent
# code, without semantic interposition so that calls within a library still inline.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
option(GRANRHEO_NATIVE "Tune for this machine's CPU (-march=native)" ON)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3 -fno-math-errno)
  if(GRANRHEO_NATIVE)
    # GCC 12's AVX-512 intrinsic headers (_mm512_sqrt_pd, inlined from std::experimental::simd)
    # trip a false -Wmaybe-uninitialized on their _mm512_undefined_pd() placeholders.
    add_compile_options(-march=native -Wno-maybe-uninitialized)
  endif()
endif()

# Sanitizer build: cmake -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   -DGRANRHEO_SANITIZE=address,undefined, then ctest --test-dir build-asan -L unit
set(GRANRHEO_SANITIZE "" CACHE STRING "sanitizers to build with, e.g. address,undefined (empty: none)")
if(GRANRHEO_SANITIZE)
  add_compile_options(-fsanitize=${GRANRHEO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GRANRHEO_SANITIZE})
endif()

# Version string stored in every output file: generated at each build (cmake/version.cmake),
# so that a rebuild after a commit stores the new version without a new configure.
set(GRANRHEO_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/granrheo_version.hpp)
add_custom_target(granrheo_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${GRANRHEO_VERSION_HEADER}
                          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
                  BYPRODUCTS ${GRANRHEO_VERSION_HEADER}
                  COMMENT "granrheo version")

add_subdirectory(core)
add_subdirectory(contact)
add_subdirectory(meanfield)
add_subdirectory(rheometer)
add_subdirectory(network)
add_subdirectory(apps)
add_subdirectory(python)

enable_testing()
add_subdirectory(tests)
