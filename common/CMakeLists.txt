add_library(gannet_common STATIC error.cpp atomic_file.cpp append_file.cpp stop_signal.cpp subprocess.cpp)
target_include_directories(gannet_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gannet_common PUBLIC fmt::fmt PRIVATE gannet_warnings)
