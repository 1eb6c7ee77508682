// A shared library without canopy_plugin_entry: the loader must refuse it by name.
extern "C" int canopy_test_not_a_plugin() { return 42; }
