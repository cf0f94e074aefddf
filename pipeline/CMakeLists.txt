zsm_add_library(zsm_pipeline pipeline zsm_core zsm_nodes zsm_media zsm_storage zsm_pose zsm_text TBB::tbb)
