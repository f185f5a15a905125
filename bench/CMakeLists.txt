# Benchmarks (Google Benchmark), one folder per library. scripts/bench.sh runs every *_bench.
foreach(dir stn planner executive server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
