# libFuzzer targets (scripts/fuzz.sh builds them in build-fuzz/ with clang, ASan and UBSan, and
# runs each for a set time). One per parser of outside input; see fuzz_common.h for what counts
# as a finding.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ZSM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang "
                      "-DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
endif()

# The checkpoint reader lives in zsm_model, which links libtorch; its header part does not need it,
# so those sources are compiled here on their own (with the one pose file they use, and media's
# npy reader, so that the fuzz build compiles only core, storage and these).
add_library(zsm_fuzz_checkpoint_reader STATIC
  ${CMAKE_SOURCE_DIR}/model/checkpoint_info.cpp ${CMAKE_SOURCE_DIR}/model/model_config.cpp
  ${CMAKE_SOURCE_DIR}/model/style_modalities.cpp ${CMAKE_SOURCE_DIR}/model/interval_features.cpp
  ${CMAKE_SOURCE_DIR}/pose/pats_skeleton.cpp)
target_include_directories(zsm_fuzz_checkpoint_reader PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_fuzz_checkpoint_reader PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_fuzz_checkpoint_reader PUBLIC zsm_core zsm_storage)
add_library(zsm_fuzz_npy_reader STATIC ${CMAKE_SOURCE_DIR}/media/npy.cpp)
target_include_directories(zsm_fuzz_npy_reader PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_fuzz_npy_reader PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_fuzz_npy_reader PUBLIC zsm_core)

function(zsm_add_fuzzer name)
  add_executable(zsm_fuzz_${name} ${name}_fuzz.cpp)
  target_compile_options(zsm_fuzz_${name} PRIVATE ${ZSM_WARNINGS} -fsanitize=fuzzer)
  target_link_options(zsm_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(zsm_fuzz_${name} PRIVATE ${ARGN})
endfunction()

zsm_add_fuzzer(openpose_json zsm_storage)
zsm_add_fuzzer(word_timings_json zsm_storage)
zsm_add_fuzzer(word_timings_csv zsm_storage)
zsm_add_fuzzer(intervals_csv zsm_storage)
zsm_add_fuzzer(pairs_csv zsm_storage)
zsm_add_fuzzer(npy zsm_fuzz_npy_reader)
zsm_add_fuzzer(checkpoint zsm_fuzz_checkpoint_reader)
zsm_add_fuzzer(pats_image zsm_storage zsm_hdf5)

add_executable(zsm_fuzz_make_seeds make_seeds_main.cpp)
target_compile_options(zsm_fuzz_make_seeds PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_fuzz_make_seeds PRIVATE zsm_fuzz_checkpoint_reader zsm_fuzz_npy_reader zsm_storage)
