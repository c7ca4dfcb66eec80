# Finds SDPA 7.3 (Debian 12: libsdpa-dev, a static library) and what its library needs, and
# defines the imported target SDPA::SDPA. Used by loopdyn's build and by its installed package
# (loopdyn is a static library: its users link SDPA too).
#
# libsdpa.a (/usr/lib/libsdpa.a, headers /usr/include/sdpa_*.h) calls
#   - MUMPS, sequential (dmumps_c; libmumps-seq-dev: libdmumps_seq, which brings its own
#     mumps_common_seq, pord, scotch, gfortran),
#   - LAPACK and BLAS (dpotrf_, dsyev_, dsteqr_, ilaenv_, dgemm_, dtrsm_, ...; Debian's
#     liblapack.so / libblas.so alternatives, OpenBLAS when libopenblas-pthread-dev is there),
#   - pthreads (its threaded Schur complement).
# The headers include <dmumps_c.h> (libmumps-headers-dev, in the default include path).
#
# Result: SDPA_FOUND, SDPA::SDPA; cache: SDPA_INCLUDE_DIR, SDPA_LIBRARY, SDPA_MUMPS_LIBRARY.

find_path(SDPA_INCLUDE_DIR sdpa_call.h)
find_path(SDPA_MUMPS_INCLUDE_DIR dmumps_c.h)
find_library(SDPA_LIBRARY NAMES libsdpa.a sdpa)
find_library(SDPA_MUMPS_LIBRARY NAMES dmumps_seq)
set(_sdpa_quiet)
if(SDPA_FIND_QUIETLY)
  set(_sdpa_quiet QUIET)
endif()
find_package(LAPACK ${_sdpa_quiet})
find_package(BLAS ${_sdpa_quiet})
find_package(Threads ${_sdpa_quiet})

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SDPA
  REQUIRED_VARS SDPA_LIBRARY SDPA_INCLUDE_DIR SDPA_MUMPS_LIBRARY SDPA_MUMPS_INCLUDE_DIR LAPACK_FOUND BLAS_FOUND
    Threads_FOUND)
mark_as_advanced(SDPA_INCLUDE_DIR SDPA_MUMPS_INCLUDE_DIR SDPA_LIBRARY SDPA_MUMPS_LIBRARY)

if(SDPA_FOUND AND NOT TARGET SDPA::SDPA)
  add_library(SDPA::SDPA UNKNOWN IMPORTED)
  set_target_properties(SDPA::SDPA PROPERTIES
    IMPORTED_LOCATION "${SDPA_LIBRARY}"
    IMPORTED_LINK_INTERFACE_LANGUAGES CXX
    INTERFACE_INCLUDE_DIRECTORIES "${SDPA_INCLUDE_DIR};${SDPA_MUMPS_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SDPA_MUMPS_LIBRARY};LAPACK::LAPACK;BLAS::BLAS;Threads::Threads")
endif()
