zsm_add_library(zsm_synth synth zsm_core zsm_media zsm_storage zsm_render PkgConfig::ESPEAK TBB::tbb)
