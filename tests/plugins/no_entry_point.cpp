// A test library that is no prsls plugin: it defines no PRSLS_PLUGIN entry points.
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 1; }
