zsm_add_library(zsm_synth synth zsm_core zsm_media zsm_storage PkgConfig::ESPEAK TBB::tbb)
