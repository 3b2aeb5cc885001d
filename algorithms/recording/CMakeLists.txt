# Recordings of planner runs (`btit plan --record`, docs/RECORDING.md): the recorder that keeps
# a planner's events (common/SearchEvents.h) and the reader of the format. No OMPL, no zlib: the
# command-line tool compresses and decompresses the file.
add_library(btit_recording Recorder.cpp RecordingReader.cpp)
target_link_libraries(btit_recording PUBLIC btit_common nlohmann_json::nlohmann_json)
install(TARGETS btit_recording EXPORT btitTargets)
btit_install_headers()
