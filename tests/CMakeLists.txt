find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: tests/unit/<module>/*.cpp, one executable per module.
file(GLOB MODULE_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir ${MODULE_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(unit_${module} ${sources})
      target_compile_options(unit_${module} PRIVATE ${MILLSIM_WARNINGS})
      target_link_libraries(unit_${module} PRIVATE millsim_lib GTest::gtest_main)
      target_compile_definitions(unit_${module} PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      # The command line's parts are not in the library: unit_app compiles the ones it tests.
      if(module STREQUAL "app")
        target_sources(unit_app PRIVATE ${PROJECT_SOURCE_DIR}/app/progress.cpp)
        target_include_directories(unit_app PRIVATE ${PROJECT_SOURCE_DIR})
      endif()
      gtest_discover_tests(unit_${module} PROPERTIES LABELS unit ENVIRONMENT "OMP_WAIT_POLICY=passive" DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()

# The module rule of docs/architecture.md sec. 1 on the #include lines (which module may include which).
add_test(NAME unit.module_rule
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/module_rule.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(unit.module_rule PROPERTIES LABELS unit)

# Verification tests: physics against analytic or published references.
file(GLOB VERIFICATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
if(VERIFICATION_SOURCES AND MILLSIM_BUILD_VERIFICATION)
  add_executable(verification ${VERIFICATION_SOURCES})
  target_compile_options(verification PRIVATE ${MILLSIM_WARNINGS})
  target_link_libraries(verification PRIVATE millsim_lib GTest::gtest_main)
  target_compile_definitions(verification PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(verification PROPERTIES LABELS verification ENVIRONMENT "OMP_WAIT_POLICY=passive" DISCOVERY_TIMEOUT 60)
endif()

# Command-line tests: the real binary on real and broken scenarios.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
if(MILLSIM_BUILD_APP)
  foreach(script ${CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:millsim> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  endforeach()
  # Two ranks polling for each other: alone on the two cores.
  if(TEST cli.mpi_run)
    set_tests_properties(cli.mpi_run PROPERTIES LABELS "cli;mpi" RUN_SERIAL TRUE)
    # Open MPI is not instrumented and keeps what MPI_Init allocated to the end: under the
    # sanitizers the MPI runs are left out (tests/unit/dem/distributed_threads_test.cpp runs the
    # slabs on in-process ranks there instead).
    if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
      set_tests_properties(cli.mpi_run PROPERTIES DISABLED TRUE)
    endif()
  endif()
endif()

# The reference runs: short runs of every cases/sala scenario compared bit for bit with
# tests/reference (scripts/compare_reference.sh; a refactoring keeps every output). Not under the
# sanitizers (slow there, and the sanitizers' own builds are not the references' optimised build).
if(MILLSIM_BUILD_APP AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME reference.compare
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/compare_reference.sh $<TARGET_FILE:millsim>)
  set_tests_properties(reference.compare PROPERTIES LABELS reference RUN_SERIAL TRUE)
endif()

# ThreadSanitizer canary (tsan preset only): a race-free and a racy parallel_for, to show that
# TSan with Archer reports real races and no false ones (tests/sanitizers/tsan_canary.cpp).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  add_executable(tsan_canary sanitizers/tsan_canary.cpp)
  target_link_libraries(tsan_canary PRIVATE millsim_lib)
  add_test(NAME tsan.canary_clean COMMAND tsan_canary clean)
  add_test(NAME tsan.canary_race COMMAND tsan_canary race)
  set_tests_properties(tsan.canary_clean PROPERTIES LABELS tsan
                       PASS_REGULAR_EXPRESSION "Archer detected OpenMP application with TSan"
                       FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
  set_tests_properties(tsan.canary_race PROPERTIES LABELS tsan
                       PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race")
endif()

# Hostile input: corpus replay and deterministic mutations (label fuzz), and with
# MILLSIM_BUILD_FUZZERS the libFuzzer targets.
add_subdirectory(fuzz)

# Runs over ranks (label mpi): the tests of tests/mpi under mpiexec on 2 ranks, and on one. As
# root, Open MPI needs OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM); --oversubscribe lets 2 ranks run on a
# machine that reports one slot.
file(GLOB MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
if(MPI_TEST_SOURCES AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_executable(mpi_tests ${MPI_TEST_SOURCES})
  target_compile_options(mpi_tests PRIVATE ${MILLSIM_WARNINGS})
  target_link_libraries(mpi_tests PRIVATE millsim_lib GTest::gtest)
  target_compile_definitions(mpi_tests PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(MILLSIM_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  foreach(ranks 1 2)
    add_test(NAME mpi.ranks${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                     $<TARGET_FILE:mpi_tests>)
    # RUN_SERIAL: ranks wait for each other by polling, and a test beside them on the two cores
    # would slow every collective.
    set_tests_properties(mpi.ranks${ranks} PROPERTIES LABELS mpi ENVIRONMENT "${MILLSIM_MPI_ENV}"
                         TIMEOUT 600 RUN_SERIAL TRUE)
  endforeach()
endif()
