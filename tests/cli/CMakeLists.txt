# tests/cli/: the `swarm` umbrella and the DDS tools as a user runs them.
swarm_script_test(cli_test)
