find_package(benchmark REQUIRED)
# One benchmark program per file bench/*_bench.cpp; each prints its figures when run.
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
# style_index_bench compares the exact scan with libfaiss's indexes; it is built only where
# Debian's libfaiss-dev is installed (setup.sh does), as nothing else in the project uses faiss.
find_package(faiss CONFIG QUIET)
find_package(OpenMP QUIET)
if(NOT faiss_FOUND OR NOT OpenMP_CXX_FOUND)
  list(FILTER _benches EXCLUDE REGEX "style_index_bench\\.cpp$")
  message(STATUS "libfaiss-dev not found: style_index_bench is not built")
endif()
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_options(${_name} PRIVATE ${ZSM_WARNINGS})
  target_link_libraries(${_name} PRIVATE zsm_pipeline zsm_synth zsm_render zsm_eval zsm_model zsm_media zsm_storage zsm_core benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE ZSM_BINARY="$<TARGET_FILE:zsm-pipeline>"
    ZSM_FIXTURES_DIR="${ZSM_FIXTURES_DIR}")
endforeach()
if(TARGET style_index_bench)
  target_link_libraries(style_index_bench PRIVATE faiss OpenMP::OpenMP_CXX)
endif()
