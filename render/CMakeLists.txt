zsm_add_library(zsm_render render zsm_core zsm_storage zsm_pose zsm_media zsm_opencv)
