zsm_add_library(zsm_media media zsm_core PkgConfig::LIBAV PkgConfig::FFTW3F zsm_opencv)
