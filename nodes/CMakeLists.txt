# Two libraries from this folder. The ingest nodes (PATS reading, raw video to PATS, the catalog
# writer) need no libtorch or OpenCV drawing: the ingest worker program (ingest_worker/) links them
# alone, so it starts in milliseconds (libtorch's link options keep it loaded by anything that
# links it, which took a worker 1.7 s to start). The others (style bank, synthesis, render) link
# the model.
file(GLOB _ingest_nodes CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/catalog_writer_node.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/interval_*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/raw_*.cpp")
file(GLOB _nodes CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM _nodes ${_ingest_nodes})

add_library(zsm_ingest_nodes STATIC ${_ingest_nodes})
target_include_directories(zsm_ingest_nodes PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_ingest_nodes PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_ingest_nodes PUBLIC zsm_core zsm_media zsm_storage zsm_pose zsm_text TBB::tbb)

add_library(zsm_nodes STATIC ${_nodes})
target_include_directories(zsm_nodes PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(zsm_nodes PRIVATE ${ZSM_WARNINGS})
target_link_libraries(zsm_nodes PUBLIC zsm_ingest_nodes zsm_model zsm_render TBB::tbb)
