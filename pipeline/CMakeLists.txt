zsm_add_library(zsm_pipeline pipeline zsm_core zsm_nodes zsm_media zsm_storage zsm_pose zsm_text zsm_model zsm_eval zsm_render zsm_study TBB::tbb)
# The worker program ingest starts (workers/): found in the build tree when not installed beside
# the running program, and built whenever the pipeline library is.
target_compile_definitions(zsm_pipeline PRIVATE ZSM_INGEST_WORKER_BUILD_PATH="$<TARGET_FILE:zsm-ingest-worker>")
add_dependencies(zsm_pipeline zsm-ingest-worker)
