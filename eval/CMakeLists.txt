zsm_add_library(zsm_eval eval zsm_core zsm_storage zsm_pose)
