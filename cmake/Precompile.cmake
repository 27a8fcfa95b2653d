# Precompiled headers: Simbody's headers (and GoogleTest's, in the tests) are parsed once instead of once per source
# file. Parsing <Simbody.h> alone takes about as long as compiling most of our sources, and 137 of the 175 sources
# include it or SimTKcommon.h (measured in a clean build: the README's build.sh, 2 jobs, no ccache).
# The libraries share one precompiled header (trochlea_engine's: they are compiled with the same flags and
# definitions), the test programs another (test_engine's), the command line its own. The header is force-included
# into every source of a target, so a source must not rely on not seeing SimTK names.
# -DTROCHLEA_PCH=OFF builds without them (same code, same results; only the build time differs).
option(TROCHLEA_PCH "Precompile Simbody's (and in the tests GoogleTest's) headers" ON)

# trochlea_precompile(TARGET [HEADER ...]): Simbody.h and the extra HEADERs, precompiled for TARGET's sources.
function(trochlea_precompile target)
  if(TROCHLEA_PCH)
    target_precompile_headers(${target} PRIVATE <Simbody.h> ${ARGN})
    # GCC silently parses the header instead when it cannot use the precompiled one (other flags): say so.
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
endfunction()

# trochlea_precompile_like(TARGET DONOR): TARGET's sources use DONOR's precompiled header (the same compile flags
# and definitions are required; -Winvalid-pch warns if they differ).
function(trochlea_precompile_like target donor)
  if(TROCHLEA_PCH)
    target_precompile_headers(${target} REUSE_FROM ${donor})
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
endfunction()
