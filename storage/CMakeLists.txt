zsm_add_library(zsm_storage storage zsm_core zsm_hdf5 SQLite::SQLite3 nlohmann_json::nlohmann_json)
