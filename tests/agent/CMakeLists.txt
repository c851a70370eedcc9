# tests/agent/: the agent's pure libraries, driven through the real sim core, and the agent
# node in matches over DDS.
swarm_test(dwa_test SOURCES dwa_test.cpp LIBS swarm::dwa swarm::sim)
if(SWARM_SANITIZE)
  # Its counting operator new/delete, inlined into gtest under the sanitizers, looks
  # mismatched to GCC 12 (malloc/free on both sides: a false positive).
  target_compile_options(dwa_test PRIVATE -Wno-mismatched-new-delete)
endif()
swarm_test(decider_test SOURCES decider_test.cpp LIBS swarm::match)
swarm_test(actions_test SOURCES actions_test.cpp LIBS swarm::match)
swarm_test(pose_fusion_test SOURCES pose_fusion_test.cpp LIBS swarm::agent)
swarm_test(stats_test SOURCES stats_test.cpp LIBS swarm::stats)
swarm_test(player_test SOURCES player_test.cpp LIBS swarm::agent)
swarm_script_test(launch_test)
swarm_script_test(dropout_test)
swarm_script_test(onboard_dropout_test SCRIPT dropout_test ARGS deploy/manifests/3v3-onboard.yaml 153)
swarm_test(teammate_reports_test SOURCES teammate_reports_test.cpp LIBS swarm::agent)
swarm_test(agent_node_test SOURCES agent_node_test.cpp LIBS swarm::agent_node swarm::match swarm::bridge spdlog::spdlog)
swarm_test(mirror_test SOURCES mirror_test.cpp LIBS swarm::match fmt::fmt)
