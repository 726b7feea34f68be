# Small programs showing how to talk to mpcue (docs/protocol.md).
add_executable(udp_client udp_client.cpp)
target_link_libraries(udp_client PRIVATE mpcue_telemetry mpcue_warnings)
set_target_properties(udp_client PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
