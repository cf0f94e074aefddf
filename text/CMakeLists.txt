zsm_add_library(zsm_text text zsm_core zsm_storage)
