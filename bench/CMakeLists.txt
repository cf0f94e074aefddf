find_package(benchmark REQUIRED)
# One benchmark program per file bench/*_bench.cpp; each prints its figures when run.
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_options(${_name} PRIVATE ${ZSM_WARNINGS})
  target_link_libraries(${_name} PRIVATE zsm_pipeline zsm_synth zsm_render zsm_eval zsm_model zsm_media zsm_storage zsm_core benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE ZSM_BINARY="$<TARGET_FILE:zsm-pipeline>"
    ZSM_FIXTURES_DIR="${ZSM_FIXTURES_DIR}")
endforeach()
