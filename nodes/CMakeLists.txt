zsm_add_library(zsm_nodes nodes zsm_core zsm_media zsm_storage zsm_pose zsm_text zsm_model zsm_render TBB::tbb)
