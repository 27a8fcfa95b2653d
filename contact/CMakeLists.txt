# contact: Embree mesh scenes and geometric queries, kept apart from the force laws (Hertz, Hunt-Crossley).
file(GLOB CONTACT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(CONTACT_SOURCES)
  add_library(trochlea_contact ${CONTACT_SOURCES})
  trochlea_precompile_like(trochlea_contact trochlea_engine)
  # The ray casts' and the overlap integrals' inner loops: -O3 (GCC's vectorizer and loop unrolling). Same bits as
  # -O2 (ISO C++ mode: no FMA contraction, no reassociation): the DM seated extension's and the built-in knee's four
  # activities' results.csv are identical. DM seated extension CPU time, 12 interleaved pairs on one core of a slow,
  # shared machine (2026-12-20): median of the pairs' ratios 0.91 (0.73 to 1.08; 9 of the 12 below 1).
  target_compile_options(trochlea_contact PRIVATE -O3)
  target_link_libraries(trochlea_contact PUBLIC trochlea_bodies embree)
else()
  add_library(trochlea_contact INTERFACE)
  target_link_libraries(trochlea_contact INTERFACE trochlea_bodies embree)
endif()
