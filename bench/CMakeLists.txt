find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BENCH_SOURCES)
  add_executable(millsim_bench ${BENCH_SOURCES})
  target_compile_options(millsim_bench PRIVATE ${MILLSIM_WARNINGS})
  target_link_libraries(millsim_bench PRIVATE millsim_lib benchmark::benchmark)
  target_compile_definitions(millsim_bench PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Side-by-side comparison with LIGGGHTS 3.8 (bench/liggghts/compare.sh): exports a settled
# scenario for LIGGGHTS and runs the millsim side from the same state.
add_executable(millsim_export_liggghts ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/export_liggghts.cpp)
target_compile_options(millsim_export_liggghts PRIVATE ${MILLSIM_WARNINGS})
target_link_libraries(millsim_export_liggghts PRIVATE millsim_lib CLI11::CLI11)

# Side-by-side comparison with CalculiX 2.20 (bench/calculix/compare.sh): writes explicit-dynamics
# decks of the FE benchmark's lining mesh at millsim's structure step.
add_executable(millsim_export_calculix ${CMAKE_CURRENT_SOURCE_DIR}/calculix/export_inp.cpp)
target_compile_options(millsim_export_calculix PRIVATE ${MILLSIM_WARNINGS})
target_link_libraries(millsim_export_calculix PRIVATE millsim_lib CLI11::CLI11)

# SPH throughput on the 3-D dam break, side by side with PySPH (bench/pysph/README.md).
add_executable(millsim_sph_bench ${CMAKE_CURRENT_SOURCE_DIR}/sph/dam_break_3d.cpp)
target_compile_options(millsim_sph_bench PRIVATE ${MILLSIM_WARNINGS})
target_link_libraries(millsim_sph_bench PRIVATE millsim_lib CLI11::CLI11)

# The rank traffic of one DEM step over slabs (bench/mpi/collectives.cpp; docs/performance.md §8).
add_executable(millsim_mpi_collectives ${CMAKE_CURRENT_SOURCE_DIR}/mpi/collectives.cpp)
target_compile_options(millsim_mpi_collectives PRIVATE ${MILLSIM_WARNINGS})
target_link_libraries(millsim_mpi_collectives PRIVATE millsim_lib)

# DEM cost per ball-step and memory per ball from the default charge to ~10^5 balls
# (bench/scale/large_charge.cpp; docs/performance.md).
add_executable(millsim_scale_bench ${CMAKE_CURRENT_SOURCE_DIR}/scale/large_charge.cpp)
target_compile_options(millsim_scale_bench PRIVATE ${MILLSIM_WARNINGS})
target_link_libraries(millsim_scale_bench PRIVATE millsim_lib CLI11::CLI11)
target_compile_definitions(millsim_scale_bench PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
