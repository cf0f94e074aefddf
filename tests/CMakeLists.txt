find_package(GTest REQUIRED)
include(GoogleTest)

# Test helpers shared by all suites (temporary dirs, small PATS-layout corpora written with HDF5).
file(GLOB _support_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(zsm_test_support STATIC ${_support_srcs})
target_include_directories(zsm_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_test_support PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_test_support PUBLIC zsm_storage zsm_core zsm_hdf5 GTest::gtest)
# Worker programs that misbehave on purpose, for the process-pool and ingest tests (tests/programs).
add_executable(zsm_fake_worker programs/fake_worker_main.cpp)
target_compile_options(zsm_fake_worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_fake_worker PRIVATE zsm_core)
add_executable(zsm_crashing_ingest_worker programs/crashing_ingest_worker_main.cpp)
target_compile_options(zsm_crashing_ingest_worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_crashing_ingest_worker PRIVATE zsm_ingest_worker)
target_link_options(zsm_crashing_ingest_worker PRIVATE LINKER:--as-needed)
# A checkpoint whose metadata and weights disagree (tests/programs), for the e2e tests.
add_executable(zsm_checkpoint_config_swap programs/checkpoint_config_swap_main.cpp)
target_compile_options(zsm_checkpoint_config_swap PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_checkpoint_config_swap PRIVATE zsm_model)

# One rank of a data-parallel training run on the toy corpus (tests/programs), for the model tests.
add_executable(zsm_data_parallel_training programs/data_parallel_training_main.cpp)
target_compile_options(zsm_data_parallel_training PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_data_parallel_training PRIVATE zsm_model)

target_compile_definitions(zsm_test_support PUBLIC
  ZSM_FIXTURES_DIR="${ZSM_FIXTURES_DIR}"
  ZSM_BINARY="$<TARGET_FILE:zsm-pipeline>"
  ZSM_FAKE_WORKER="$<TARGET_FILE:zsm_fake_worker>"
  ZSM_CRASHING_INGEST_WORKER="$<TARGET_FILE:zsm_crashing_ingest_worker>"
  ZSM_CHECKPOINT_CONFIG_SWAP="$<TARGET_FILE:zsm_checkpoint_config_swap>")
# The checkout itself (configs/, scripts/), for tests that run its scripts; private so that only
# temp_dir.cpp sees it.
target_compile_definitions(zsm_test_support PRIVATE ZSM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Only the fake worker: the crashing ingest worker links the ingest nodes, and is built by the
# suites that run it (pipeline), so that the suites without them build without it (the sanitizer
# build, scripts/sanitize.sh).
add_dependencies(zsm_test_support zsm_fake_worker)

# zsm_add_test_suite(AREA LIBS...): one executable per area, from tests/AREA/*_test.cpp.
function(zsm_add_test_suite area)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp")
  if(NOT _srcs)
    return()
  endif()
  add_executable(zsm_${area}_tests ${_srcs})
  target_compile_options(zsm_${area}_tests PRIVATE ${ZSM_WARNINGS})
  target_link_libraries(zsm_${area}_tests PRIVATE zsm_test_support ${ARGN} GTest::gtest_main GTest::gmock)
  # One ctest test per GoogleTest suite (TEST/TEST_F's first name, read from the sources), not per
  # case: a suite's SetUpTestSuite (a corpus, a trained model, a bank) then runs once, and every
  # process start (libtorch's static initialisation costs about 0.5 s) is paid once per suite.
  # --output-on-failure shows which case failed.
  set(_suites "")
  set(_cases 0)
  foreach(_src ${_srcs})
    file(STRINGS "${_src}" _lines REGEX "^TEST(_F)?\\([A-Za-z0-9_]+,")
    foreach(_line ${_lines})
      math(EXPR _cases "${_cases} + 1")
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" _suite "${_line}")
      list(APPEND _suites ${_suite})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES _suites)
  foreach(_suite ${_suites})
    add_test(NAME ${_suite} COMMAND zsm_${area}_tests --gtest_filter=${_suite}.* WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${_suite} PROPERTIES LABELS ${area})
  endforeach()
  # Every case the binary holds is in one of those suites (a case written another way would
  # otherwise never run).
  add_test(NAME ${area}_suites_cover_every_case
           COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:zsm_${area}_tests> -DCASES=${_cases}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/count_listed_cases.cmake)
  set_tests_properties(${area}_suites_cover_every_case PROPERTIES LABELS ${area})
endfunction()

pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

zsm_add_test_suite(core zsm_core)
zsm_add_test_suite(media zsm_media PkgConfig::MATIO)
zsm_add_test_suite(storage zsm_storage)
zsm_add_test_suite(nodes zsm_nodes)
zsm_add_test_suite(ingest_worker zsm_ingest_worker zsm_ingest_worker_client)
zsm_add_test_suite(pipeline zsm_pipeline)
zsm_add_test_suite(synth zsm_synth zsm_eval)
zsm_add_test_suite(render zsm_render)
zsm_add_test_suite(pose zsm_pose zsm_storage)  # the fixtures are read with storage/openpose_json
zsm_add_test_suite(eval zsm_eval)
zsm_add_test_suite(study zsm_study)
zsm_add_test_suite(text zsm_text)
zsm_add_test_suite(model zsm_model zsm_eval)
zsm_add_test_suite(e2e zsm_storage zsm_media)
if(TARGET zsm_ingest_worker_tests)  # the worker read node's test runs the real worker
  add_dependencies(zsm_ingest_worker_tests zsm-ingest-worker)
  target_compile_definitions(zsm_ingest_worker_tests PRIVATE ZSM_INGEST_WORKER_PROGRAM="$<TARGET_FILE:zsm-ingest-worker>")
endif()
if(TARGET zsm_pipeline_tests)
  add_dependencies(zsm_pipeline_tests zsm_crashing_ingest_worker)
endif()
if(TARGET zsm_model_tests)
  add_dependencies(zsm_model_tests zsm_data_parallel_training)
  target_compile_definitions(zsm_model_tests PRIVATE ZSM_DATA_PARALLEL_TRAINING="$<TARGET_FILE:zsm_data_parallel_training>")
endif()
if(TARGET zsm_e2e_tests)
  add_dependencies(zsm_e2e_tests zsm-pipeline zsm_checkpoint_config_swap)
endif()

# The ingest worker starts once per job of every ingest: it must not load libtorch or OpenCV
# (libtorch alone took it 1.7 s to start). Its dynamic section lists what the loader maps.
add_test(NAME IngestWorkerLoadsNoLibtorchOrOpenCV
         COMMAND sh -c "readelf -d \"$0\" | grep NEEDED > /dev/null && ! readelf -d \"$0\" | grep -E 'NEEDED.*(libtorch|libc10|libopencv)'"
                 $<TARGET_FILE:zsm-ingest-worker>)
set_tests_properties(IngestWorkerLoadsNoLibtorchOrOpenCV PROPERTIES LABELS ingest_worker)
