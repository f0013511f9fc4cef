// A test plugin built, it says, for another ABI: prsls must refuse it by name, unregistered.
extern "C" __attribute__((visibility("default"))) const char* prsls_plugin_abi() { return "prsls-plugin-0 prsls-0.1"; }
extern "C" __attribute__((visibility("default"))) void prsls_plugin_register() {}
