# The only library that includes torch headers.
zsm_add_library(zsm_model model zsm_core zsm_storage zsm_pose zsm_torch)
