zsm_add_library(zsm_core core PkgConfig::XXHASH nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
