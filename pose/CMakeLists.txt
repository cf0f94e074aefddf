zsm_add_library(zsm_pose pose zsm_core)
