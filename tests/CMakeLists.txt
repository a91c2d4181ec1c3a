find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per source file (tests/<stage>/<name>_test.cpp); tests/support/ holds the
# independent references (brute-force VCM, analytic shapes) that the fast paths are checked against.
file(GLOB VCM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
file(GLOB VCM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(vcm_tests ${VCM_TEST_SOURCES} ${VCM_TEST_SUPPORT})
target_include_directories(vcm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vcm_tests PRIVATE vcm GTest::gtest GTest::gtest_main TBB::tbb)
target_compile_definitions(vcm_tests PRIVATE
  VCM_CLI_PATH="$<TARGET_FILE:vcm_cli>"
  VCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VCM_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(vcm_tests vcm_cli)
gtest_discover_tests(vcm_tests DISCOVERY_TIMEOUT 60)

# The Python module's suite (tests/python, pytest from python3-pytest), against the program built
# here: PYTHONPATH points at build/python, VCM_CLI at the vcm program.
if(TARGET vcm_python)
  add_dependencies(vcm_tests vcm_python)
  add_test(NAME python_suite
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_suite PROPERTIES
                       ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:vcm_python>;VCM_CLI=$<TARGET_FILE:vcm_cli>"
                       TIMEOUT 900)
endif()

# `mpirun -np 2` and `-np 3 vcm estimate` against one process (tests/cli/mpi_estimate_test.sh),
# where the program has MPI (CMakeLists.txt, VCM_WITH_MPI) and FindMPI found a launcher. Under
# AddressSanitizer without leak checks: Open MPI keeps allocations past MPI_Finalize, which
# LeakSanitizer reports (a process that mpirun did not start never initialises MPI).
if(VCM_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_estimate
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_estimate_test.sh $<TARGET_FILE:vcm_cli> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_estimate_test)
  set_tests_properties(mpi_estimate PROPERTIES TIMEOUT 120)
  if(VCM_SANITIZE)
    set_tests_properties(mpi_estimate PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1")
  endif()
endif()
