zsm_add_library(zsm_synth synth zsm_core zsm_media zsm_storage zsm_pose zsm_eval zsm_text zsm_render PkgConfig::ESPEAK TBB::tbb)
