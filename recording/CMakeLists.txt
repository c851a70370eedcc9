# recording/: every topic recorded and replayed. mcap/: the MCAP file format (swarm::mcap,
# no DDS), the recorder and player on DDS (swarm::recorder) and record/replay/info;
# render/: recordings drawn as video, PNG frames and state timelines (OpenCV).
add_subdirectory(mcap)
add_subdirectory(render)  # swarm::replay always; the drawing with OpenCV
