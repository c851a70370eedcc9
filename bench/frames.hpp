#pragma once
#include <string>
namespace swarm::bench {
// `swarm bench frames` (issue #16, item 4): camera frames (640x480 and 1280x720 mono8) at 30 Hz
// on swarm/camera/image (its table QoS: best effort, keep last 1) from a child process to a
// reader here, per vendor and network profile: publication-to-callback latency (the frame's
// stamp, taken just before the write, to the reader's callback; one host clock) and frames
// lost; prints the figures; returns the exit code.
int run_frames(int frames, int domain);
// The writing side of one row (the child): `frames` frames of `width`x`height` at 30 Hz.
int run_frame_source(const std::string& backend, const std::string& network, int domain, int width, int height,
                     int frames);
}  // namespace swarm::bench
