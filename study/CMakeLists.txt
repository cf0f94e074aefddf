zsm_add_library(zsm_study study zsm_core zsm_storage zsm_pose nlohmann_json::nlohmann_json)
