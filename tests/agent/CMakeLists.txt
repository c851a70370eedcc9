# tests/agent/: the agent's pure libraries, driven through the real sim core.
swarm_test(dwa_test SOURCES dwa_test.cpp LIBS swarm_dwa)
swarm_test(decider_test SOURCES decider_test.cpp LIBS swarm_agent)
