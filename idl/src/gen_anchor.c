/* Empty: lets CMake wrap the idlc-generated sources in a static library. */
