# trochlea: a Simbody knee engine for patellar tracking and patellofemoral contact after TKA.
cmake_minimum_required(VERSION 3.20)
project(trochlea VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Debian's Simbody 3.7 is built without NDEBUG and some of its inline State classes have debug-only members:
# code that includes Simbody must not define NDEBUG either, or it sees another layout (ODR violation: a segfault
# in ListOfDependents::notePrerequisiteChange once a cache entry has dependents, e.g. with Force::Gravity).
# So Release here means -O2 without -DNDEBUG, for every target (the contact library adds -O3: contact/CMakeLists.txt).
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no NDEBUG: see above)" FORCE)

option(TROCHLEA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TROCHLEA_BUILD_BENCH "Build the Google Benchmark programs" OFF)
include(cmake/Precompile.cmake)

find_package(Simbody 3.7 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(TBB REQUIRED)

# Version and git hash are stamped into every output file header. The hash is taken at every build (not only at
# configure time), so a rebuilt binary never reports an older commit; "-modified" marks a tree with local changes.
set(TROCHLEA_GIT_HASH_HEADER "${CMAKE_BINARY_DIR}/generated/trochlea_git_hash.h")
set(TROCHLEA_GIT_HASH_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DOUTPUT=${TROCHLEA_GIT_HASH_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/GitHash.cmake)
execute_process(COMMAND ${TROCHLEA_GIT_HASH_COMMAND})
add_custom_target(trochlea_git_hash ALL COMMAND ${TROCHLEA_GIT_HASH_COMMAND}
  BYPRODUCTS ${TROCHLEA_GIT_HASH_HEADER} COMMENT "" VERBATIM)
set(TROCHLEA_DATA_DIR "${CMAKE_SOURCE_DIR}/data")
# The shared folder (the DM knee's geometry for the tests that use it); a worktree elsewhere passes -DTROCHLEA_SHARED_DIR.
if(NOT DEFINED TROCHLEA_SHARED_DIR)
  set(TROCHLEA_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared")
endif()

# One library per folder; dependencies point one way:
# engine <- bodies <- {forces, contact} <- knee <- studies <- app
add_subdirectory(engine)
add_subdirectory(bodies)
add_subdirectory(forces)
add_subdirectory(contact)
add_subdirectory(knee)
add_subdirectory(studies)
add_subdirectory(app)

if(TROCHLEA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TROCHLEA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
