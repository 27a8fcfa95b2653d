# app: the trochlea command line, a thin shell over the libraries.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(trochlea ${APP_SOURCES})
trochlea_precompile(trochlea)
target_link_libraries(trochlea PRIVATE trochlea_studies Boost::program_options)
add_dependencies(trochlea trochlea_git_hash)  # main.cpp prints the hash
