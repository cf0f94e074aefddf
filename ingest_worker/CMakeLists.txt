# The ingest worker (ingest_worker/main.cpp says what it is). Three targets:
#  - zsm_ingest_worker: its protocol and service, for the program, for ingest's side of the
#    protocol (pipeline/ingest_graph) and for the test doubles under tests/programs;
#  - zsm-ingest-worker: the program. --as-needed: it loads only the shared libraries it calls (HDF5,
#    xxHash, ...), not those the static libraries' other objects would want; no libtorch, no OpenCV;
#  - zsm_ingest_worker_program: how ingest finds the program; it knows the program's build path, and
#    building it builds the program.
add_library(zsm_ingest_worker STATIC protocol.cpp service.cpp)
target_include_directories(zsm_ingest_worker PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_worker PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_worker PUBLIC zsm_ingest_nodes zsm_storage zsm_core nlohmann_json::nlohmann_json)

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
