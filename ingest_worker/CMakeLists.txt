# The ingest worker (ingest_worker/main.cpp says what it is), both of its ends. Five targets:
#  - zsm_ingest_worker_protocol: its messages, for both ends;
#  - zsm_ingest_worker_client: ingest's end, the flow-graph node that sends the requests to the
#    worker processes (core/process_pool) and turns their replies into outcomes
#    (interval_worker_read_node);
#  - zsm_ingest_worker: its service (over the ingest nodes), for the program and for the test
#    doubles under tests/programs;
#  - zsm-ingest-worker: the program. --as-needed: it loads only the shared libraries it calls (HDF5,
#    xxHash, ...), not those the static libraries' other objects would want; no libtorch, no OpenCV;
#  - zsm_ingest_worker_program: how ingest finds the program; it knows the program's build path, and
#    building it builds the program.
add_library(zsm_ingest_worker_protocol STATIC protocol.cpp)
target_include_directories(zsm_ingest_worker_protocol PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_worker_protocol PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_worker_protocol PUBLIC zsm_storage zsm_core nlohmann_json::nlohmann_json)

add_library(zsm_ingest_worker_client STATIC interval_worker_read_node.cpp)
target_include_directories(zsm_ingest_worker_client PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_worker_client PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_worker_client PUBLIC zsm_ingest_worker_protocol zsm_ingest_nodes zsm_core)

add_library(zsm_ingest_worker STATIC service.cpp)
target_include_directories(zsm_ingest_worker PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_worker PUBLIC zsm_ingest_worker_protocol zsm_ingest_nodes zsm_core)

add_executable(zsm-ingest-worker main.cpp)
target_compile_options(zsm-ingest-worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm-ingest-worker PRIVATE zsm_ingest_worker)
target_link_options(zsm-ingest-worker PRIVATE LINKER:--as-needed)

add_library(zsm_ingest_worker_program STATIC program.cpp)
target_include_directories(zsm_ingest_worker_program PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_worker_program PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_worker_program PUBLIC zsm_core)
target_compile_definitions(zsm_ingest_worker_program PRIVATE ZSM_INGEST_WORKER_BUILD_PATH="$<TARGET_FILE:zsm-ingest-worker>")
add_dependencies(zsm_ingest_worker_program zsm-ingest-worker)
