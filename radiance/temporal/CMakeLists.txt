# radiance/temporal: Records over time: lifespans, reprojection, temporal records, the record store and its journal, the sequence.
add_library(trc_temporal STATIC change_detection.cpp frame_stats.cpp gather_update.cpp journal.cpp record_io.cpp record_store.cpp reprojection.cpp sequence.cpp temporal.cpp temporal_record.cpp)
target_link_libraries(trc_temporal PUBLIC trc_modes)
