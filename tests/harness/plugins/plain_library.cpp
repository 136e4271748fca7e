// A test shared library that exports a function but is no lipbench plugin.

extern "C" __attribute__((visibility("default"))) int plain_library_answer() { return 42; }
