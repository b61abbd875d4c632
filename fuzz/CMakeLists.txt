# libFuzzer targets; configure with CXX=clang++ -DPROPSENSE_BUILD_FUZZ=ON.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "PROPSENSE_BUILD_FUZZ needs clang; fuzz targets skipped")
  return()
endif()
add_executable(fuzz_csv_reader fuzz_csv_reader.cc)
target_compile_options(fuzz_csv_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_csv_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_csv_reader PRIVATE propsense::train)
