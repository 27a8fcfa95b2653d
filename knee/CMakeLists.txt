# knee: assembles the Simbody knee from a model description, solves equilibrium, runs activities, records outputs.
file(GLOB KNEE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(KNEE_SOURCES)
  add_library(trochlea_knee ${KNEE_SOURCES})
  trochlea_precompile_like(trochlea_knee trochlea_engine)
  target_link_libraries(trochlea_knee PUBLIC trochlea_forces trochlea_contact)
  add_dependencies(trochlea_knee trochlea_git_hash)  # KneeRecorder.cpp stamps the hash
else()
  add_library(trochlea_knee INTERFACE)
  target_link_libraries(trochlea_knee INTERFACE trochlea_forces trochlea_contact)
endif()
