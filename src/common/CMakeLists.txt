# Small helpers every layer may use, in one place: errno as text, writing a
# file durably, the median and percentiles (header only), Expected and the
# log throttle (header only).
add_library(firetrack_common STATIC durable_file.cpp errno_text.cpp posix_file_calls.cpp)
target_include_directories(firetrack_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_common PRIVATE firetrack_warnings)
