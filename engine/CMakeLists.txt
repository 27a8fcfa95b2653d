# engine: units, errors, the model description (SI) and its YAML reader, the Newton solver, CSV output.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trochlea_engine ${ENGINE_SOURCES})
trochlea_precompile(trochlea_engine)
target_include_directories(trochlea_engine PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
add_dependencies(trochlea_engine trochlea_git_hash)
target_link_libraries(trochlea_engine PUBLIC ${Simbody_LIBRARIES} Eigen3::Eigen yaml-cpp tinyxml2::tinyxml2)
target_include_directories(trochlea_engine SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
target_compile_definitions(trochlea_engine PUBLIC
  TROCHLEA_VERSION="${PROJECT_VERSION}"
  TROCHLEA_DATA_DIR="${TROCHLEA_DATA_DIR}")
