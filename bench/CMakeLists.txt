# Benchmarks: never part of the test run. Each bench_*.cc is one executable.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE propsense::plant propsense::train)
  if(TARGET benchmark::benchmark)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE PROPSENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  propsense_set_warnings(${name})
endforeach()
# bench_lm times libtrain's internal damped solver (internal/damped_solve.h) directly.
target_include_directories(bench_lm PRIVATE ${PROJECT_SOURCE_DIR}/libtrain/src)
