# firetrack-campaign's logic: trials drawn from distributions, each run in a
# worker process through the simulated incident harness, and the figures
# over them. Not part of the daemon.
add_library(firetrack_campaign STATIC
            campaign_pictures.cpp campaign_progress.cpp campaign_run.cpp campaign_summary.cpp
            distributions.cpp process_pool.cpp trial_draw.cpp trial_random.cpp trial_result.cpp
            trial_worker.cpp world_reach.cpp)
target_include_directories(firetrack_campaign PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_campaign PUBLIC firetrack_harness nlohmann_json::nlohmann_json
                                                opencv_core opencv_imgproc opencv_imgcodecs
                                         PRIVATE firetrack_warnings)
