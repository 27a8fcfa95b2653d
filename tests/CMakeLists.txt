# One GoogleTest executable per source folder; tests mirror the folders and link only what they test.
find_package(GTest REQUIRED)
include(GoogleTest)
set(AREA_LIB_engine trochlea_engine)
set(AREA_LIB_bodies trochlea_bodies)
set(AREA_LIB_forces trochlea_forces)
set(AREA_LIB_contact trochlea_contact)
set(AREA_LIB_knee trochlea_knee)
set(AREA_LIB_studies trochlea_studies)
foreach(area engine bodies forces contact knee studies)
  file(GLOB AREA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(AREA_TESTS)
    add_executable(test_${area} ${AREA_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/TestPaths.cpp)
    target_link_libraries(test_${area} PRIVATE ${AREA_LIB_${area}} GTest::gtest GTest::gtest_main)
    if(area STREQUAL "engine")
      trochlea_precompile(test_engine <gtest/gtest.h>)
    else()
      trochlea_precompile_like(test_${area} test_engine)
    endif()
    target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${area} PRIVATE
      TROCHLEA_SHARED_DIR="${TROCHLEA_SHARED_DIR}" TROCHLEA_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
    gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()
# The knee tests press DM's button on the contact tests' meshes (test::flatGrid).
target_sources(test_knee PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/contact/ContactTestMeshes.cpp)

# The command line, end to end.
add_test(NAME cli.commands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:trochlea>
         ${TROCHLEA_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch/cli)
