# PROPSENSE_BLAS: the network objective's normal equations (J^T J, J^T e) through OpenBLAS's
# dsyrk / dgemv, and trainlm/trainbr's damped Cholesky through the LAPACK in the same library
# (dpotrf / dpotrs / dtrtri; Debian: libopenblas-dev; DYNAMIC_ARCH, so the binary stays portable
# and the kernels are chosen for the CPU at run time). ON by default when OpenBLAS is found; OFF (or not
# found) keeps the Eigen path. propsense_use_blas(<target>) links it privately and defines
# PROPSENSE_HAVE_BLAS for that target only (cblas.h never reaches a public header).
option(PROPSENSE_BLAS "Normal equations (dsyrk/dgemv) and LM damped solves (dpotrf) through OpenBLAS when it is found" ON)
set(PROPSENSE_HAVE_BLAS OFF)
if(PROPSENSE_BLAS)
  find_package(OpenBLAS CONFIG QUIET)
  if(OpenBLAS_FOUND AND OpenBLAS_LIBRARIES AND EXISTS "${OpenBLAS_INCLUDE_DIRS}/cblas.h")
    set(PROPSENSE_HAVE_BLAS ON)
    message(STATUS "propsense: normal equations through OpenBLAS ${OpenBLAS_VERSION} (${OpenBLAS_LIBRARIES})")
  else()
    message(STATUS "propsense: OpenBLAS not found (apt-get install libopenblas-dev); normal equations through Eigen")
  endif()
endif()

function(propsense_use_blas target)
  if(PROPSENSE_HAVE_BLAS)
    target_compile_definitions(${target} PRIVATE PROPSENSE_HAVE_BLAS=1)
    target_include_directories(${target} SYSTEM PRIVATE ${OpenBLAS_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${OpenBLAS_LIBRARIES})
  endif()
endfunction()
