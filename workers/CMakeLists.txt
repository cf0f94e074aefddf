# Programs the pipeline starts as child processes. --as-needed: the worker loads only the shared
# libraries it calls (HDF5, xxHash, ...), not those the static libraries' other objects would want.
add_executable(zsm-ingest-worker ingest_worker_main.cpp)
target_compile_options(zsm-ingest-worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm-ingest-worker PRIVATE zsm_ingest_nodes zsm_storage zsm_core)
target_link_options(zsm-ingest-worker PRIVATE LINKER:--as-needed)
