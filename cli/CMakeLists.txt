file(GLOB _cli_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(zsm-pipeline ${_cli_srcs})
target_compile_options(zsm-pipeline PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm-pipeline PRIVATE zsm_pipeline zsm_eval zsm_synth zsm_render zsm_pose zsm_text zsm_model zsm_media zsm_study zsm_storage zsm_core CLI11::CLI11)
